// Whole-file reads and crash-safe writes.
//
// WriteFileAtomically writes the new contents to a temporary file in the target's directory,
// flushes it to disk (fsync), renames it over the target and syncs the directory, so that a
// reader (or a run resumed after a crash) sees either the old file or the new one, never a
// torn mixture. POSIX rename() is atomic within one file system, which is why the temporary
// file lives beside the target.
#pragma once

#include "src/core/error.h"

#include <string>
#include <string_view>

namespace synth {

// The file's bytes; an Error naming the file and the system's reason when it cannot be read.
Expected<std::string> ReadTextFile(const std::string& path);

// Replaces `path` by `contents` atomically (see above). On failure returns false, leaves the
// old file as it was, removes the temporary file and, when `error` is not null, stores a
// message naming the path and the system's reason.
bool WriteFileAtomically(const std::string& path, std::string_view contents, std::string* error);

}  // namespace synth

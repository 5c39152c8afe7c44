#include "src/io/file_util.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <system_error>

namespace synth {
namespace {

std::string SystemMessage(int error_number) { return std::system_category().message(error_number); }

// Closes a descriptor on scope exit unless released.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Closes now and returns close()'s result (0 on success).
  int Close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result;
  }

 private:
  int fd_;
};

std::string DirectoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string BaseNameOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void SetError(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
}

}  // namespace

Expected<std::string> ReadTextFile(const std::string& path) {
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) {
    return Fail(Error{path, 0, 0, "", "cannot open file: " + SystemMessage(errno)});
  }
  struct stat info {};
  if (::fstat(fd.get(), &info) == 0 && S_ISDIR(info.st_mode)) {
    return Fail(Error{path, 0, 0, "", "cannot read file: it is a directory"});
  }
  std::string contents;
  if (info.st_size > 0) contents.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t count = ::read(fd.get(), buffer, sizeof(buffer));
    if (count == 0) break;
    if (count < 0) {
      if (errno == EINTR) continue;
      return Fail(Error{path, 0, 0, "", "cannot read file: " + SystemMessage(errno)});
    }
    contents.append(buffer, static_cast<std::size_t>(count));
  }
  return contents;
}

bool WriteFileAtomically(const std::string& path, std::string_view contents, std::string* error) {
  static std::atomic<unsigned> counter{0};
  const std::string directory = DirectoryOf(path);
  const std::string base = BaseNameOf(path);
  if (base.empty()) {
    SetError(error, path + ": cannot write: the path names a directory");
    return false;
  }

  // A fresh temporary name beside the target; O_EXCL so that two writers never share one.
  std::string temp_path;
  int raw_fd = -1;
  for (int attempt = 0; attempt < 100 && raw_fd < 0; ++attempt) {
    temp_path = (directory == "/" ? std::string("/") : directory + "/") + "." + base + ".tmp." +
                std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
    raw_fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (raw_fd < 0 && errno != EEXIST) break;
  }
  if (raw_fd < 0) {
    SetError(error, path + ": cannot create a temporary file in " + directory + ": " +
                        SystemMessage(errno));
    return false;
  }
  FileDescriptor fd(raw_fd);
  auto fail = [&](const std::string& what, int error_number) {
    SetError(error, path + ": " + what + ": " + SystemMessage(error_number));
    if (fd.get() >= 0) fd.Close();
    ::unlink(temp_path.c_str());
    return false;
  };

  // Keep the permissions of a file being replaced.
  struct stat target_info {};
  if (::stat(path.c_str(), &target_info) == 0) {
    if (S_ISDIR(target_info.st_mode)) return fail("cannot write", EISDIR);
    ::fchmod(fd.get(), target_info.st_mode & 07777);
  }

  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t count = ::write(fd.get(), contents.data() + written, contents.size() - written);
    if (count < 0) {
      if (errno == EINTR) continue;
      return fail("cannot write temporary file " + temp_path, errno);
    }
    written += static_cast<std::size_t>(count);
  }
  if (::fsync(fd.get()) != 0) return fail("cannot flush temporary file " + temp_path, errno);
  if (fd.Close() != 0) return fail("cannot close temporary file " + temp_path, errno);
  if (::rename(temp_path.c_str(), path.c_str()) != 0) {
    return fail("cannot rename " + temp_path + " over the target", errno);
  }

  // Make the rename itself durable. Some file systems cannot sync a directory; the data is in
  // place regardless, so that is not reported as a failure.
  FileDescriptor dir_fd(::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir_fd.get() >= 0) ::fsync(dir_fd.get());
  return true;
}

}  // namespace synth

#include "src/core/error.h"

namespace synth {

std::string Error::ToString() const {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) {
      out += ":" + std::to_string(line);
      if (column > 0) out += ":" + std::to_string(column);
    }
    out += ": ";
  }
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

std::string ToString(const ErrorList& errors) {
  std::string out;
  for (const Error& error : errors) {
    if (!out.empty()) out += "\n";
    out += error.ToString();
  }
  return out;
}

}  // namespace synth

// Errors for bad user input. An Error carries where the problem is (file, line, column, key
// path) so that the CLI can print "file:line:col: key: message". Input readers collect every
// problem they find in one pass into an ErrorList instead of stopping at the first.
#pragma once

#include <expected>
#include <string>
#include <vector>

namespace synth {

struct Error {
  std::string file;     // empty when the input is not a file
  int line = 0;         // 1-based; 0 when unknown
  int column = 0;       // 1-based; 0 when unknown
  std::string key;      // key path such as "equations[2]" or "points[3][0]"; may be empty
  std::string message;  // what was wrong and what was expected

  // "file:line:col: key: message", leaving out the parts that are unknown.
  std::string ToString() const;
};

using ErrorList = std::vector<Error>;

// Result of an operation on user input: a value, or every problem found.
template <typename T>
using Expected = std::expected<T, ErrorList>;

inline std::unexpected<ErrorList> Fail(Error error) {
  return std::unexpected<ErrorList>(ErrorList{std::move(error)});
}
inline std::unexpected<ErrorList> Fail(ErrorList errors) {
  return std::unexpected<ErrorList>(std::move(errors));
}

// All errors joined by newlines.
std::string ToString(const ErrorList& errors);

}  // namespace synth

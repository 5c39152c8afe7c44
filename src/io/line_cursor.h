// A cursor over line-oriented text, for the parsers of synth's own text formats (checkpoints,
// the solution cache): one line at a time (LF or CRLF), then one field at a time within it.
#pragma once

#include <cstddef>
#include <string_view>

namespace synth {

struct LineCursor {
  explicit LineCursor(std::string_view all) : text(all) {}

  std::string_view text;
  std::size_t pos = 0;         // start of the next line
  std::size_t line_start = 0;  // offset of the current line in text
  std::string_view line;       // the current line without its line end
  std::string_view rest;       // the unread part of line
  int line_number = 0;         // 1-based number of the current line

  // Moves to the next line. At the end of the text the line becomes empty, line_number
  // counts one line past the end (where "unexpected end of file" is reported), and the
  // result is false.
  bool Next() {
    if (pos >= text.size()) {
      ++line_number;
      line = rest = std::string_view();
      return false;
    }
    line_start = pos;
    const std::size_t end = text.find('\n', pos);
    const std::size_t line_end = end == std::string_view::npos ? text.size() : end;
    line = text.substr(pos, line_end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    rest = line;
    pos = end == std::string_view::npos ? text.size() : end + 1;
    ++line_number;
    return true;
  }

  // The next field of the current line (consumed), fields being separated by runs of the
  // characters in `separators`; empty at the end of the line.
  std::string_view NextField(std::string_view separators) {
    std::size_t i = 0;
    while (i < rest.size() && separators.find(rest[i]) != std::string_view::npos) ++i;
    std::size_t j = i;
    while (j < rest.size() && separators.find(rest[j]) == std::string_view::npos) ++j;
    const std::string_view field = rest.substr(i, j - i);
    rest.remove_prefix(j);
    return field;
  }

  // 1-based column of a field of the current line, and the column just past the line.
  int Column(std::string_view field) const {
    return static_cast<int>(field.data() - line.data()) + 1;
  }
  int EndColumn() const { return static_cast<int>(line.size()) + 1; }
};

}  // namespace synth

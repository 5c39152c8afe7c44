#include "src/io/csv.h"

#include "src/io/file_util.h"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <system_error>
#include <utility>

namespace synth {

int CsvTable::Column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// A cursor over the text that knows its 1-based line and column.
class CsvScanner {
 public:
  CsvScanner(std::string_view text, const std::string& file) : text_(text), file_(file) {
    if (text_.starts_with("\xEF\xBB\xBF")) {  // UTF-8 byte-order mark
      pos_ = 3;
      line_start_ = 3;
    }
  }

  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return text_[pos_]; }
  int line() const { return line_; }
  int column() const { return static_cast<int>(pos_ - line_start_) + 1; }

  // True (and consumes it) when the cursor is at LF or CRLF.
  bool ConsumeLineEnd() {
    if (pos_ < text_.size() && text_[pos_] == '\n') {
      ++pos_;
      NewLine();
      return true;
    }
    if (pos_ + 1 < text_.size() && text_[pos_] == '\r' && text_[pos_ + 1] == '\n') {
      pos_ += 2;
      NewLine();
      return true;
    }
    return false;
  }
  bool AtLineEnd() const {
    return pos_ < text_.size() &&
           (text_[pos_] == '\n' ||
            (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n'));
  }

  // Reads one field starting at the cursor; leaves the cursor on the separator, the line end
  // or the end of text. Returns false on an unrecoverable error (unterminated quote).
  bool ReadField(std::string* field, ErrorList* errors) {
    field->clear();
    if (!AtEnd() && Peek() == '"') {
      const int start_line = line_;
      const int start_column = column();
      ++pos_;
      while (true) {
        if (AtEnd()) {
          errors->push_back({file_, start_line, start_column, "",
                             "quoted field is never closed; expected a closing '\"'"});
          return false;
        }
        const char c = text_[pos_];
        if (c == '"') {
          if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '"') {
            field->push_back('"');
            pos_ += 2;
            continue;
          }
          ++pos_;
          break;
        }
        field->push_back(c);
        ++pos_;
        if (c == '\n') NewLine();
      }
      if (!AtEnd() && Peek() != ',' && !AtLineEnd()) {
        errors->push_back({file_, line_, column(), "",
                           "unexpected character after a closing quote; expected ',' or the "
                           "end of the line"});
        while (!AtEnd() && Peek() != ',' && !AtLineEnd()) ++pos_;
      }
      return true;
    }
    bool reported_quote = false;
    while (!AtEnd() && Peek() != ',' && !AtLineEnd()) {
      const char c = text_[pos_];
      if (c == '"' && !reported_quote) {
        errors->push_back({file_, line_, column(), "",
                           "double quote inside an unquoted field; enclose the field in double "
                           "quotes and double the quote"});
        reported_quote = true;
      }
      field->push_back(c);
      ++pos_;
    }
    return true;
  }

  void Advance() { ++pos_; }

 private:
  void NewLine() {
    ++line_;
    line_start_ = pos_;
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
};

bool NeedsQuotes(std::string_view field, bool only_field) {
  if (field.empty()) return only_field;
  return field.find_first_of(",\"\r\n") != std::string_view::npos;
}

void AppendField(std::string_view field, bool only_field, std::string* out) {
  if (!NeedsQuotes(field, only_field)) {
    out->append(field);
    return;
  }
  out->push_back('"');
  for (const char c : field) {
    if (c == '"') out->push_back('"');
    out->push_back(c);
  }
  out->push_back('"');
}

void AppendRecord(const std::vector<std::string>& record, std::string_view line_end,
                  std::string* out) {
  for (std::size_t i = 0; i < record.size(); ++i) {
    if (i > 0) out->push_back(',');
    AppendField(record[i], record.size() == 1, out);
  }
  out->append(line_end);
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i];
    char y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace

Expected<CsvTable> ParseCsv(std::string_view text, const std::string& file_name_for_errors) {
  CsvScanner scanner(text, file_name_for_errors);
  ErrorList errors;
  std::vector<std::vector<std::string>> records;
  std::vector<int> record_lines;
  bool fatal = false;
  while (!scanner.AtEnd() && !fatal) {
    if (scanner.ConsumeLineEnd()) continue;  // an empty line
    const int record_line = scanner.line();
    std::vector<std::string> record;
    std::string field;
    while (true) {
      if (!scanner.ReadField(&field, &errors)) {
        fatal = true;
        break;
      }
      record.push_back(std::move(field));
      if (!scanner.AtEnd() && scanner.Peek() == ',') {
        scanner.Advance();
        continue;
      }
      scanner.ConsumeLineEnd();
      break;
    }
    if (fatal) break;
    records.push_back(std::move(record));
    record_lines.push_back(record_line);
  }
  if (records.empty() && !fatal) {
    errors.push_back({file_name_for_errors, 1, 0, "", "empty CSV file; expected a header line"});
  }
  if (!records.empty()) {
    const std::size_t width = records[0].size();
    for (std::size_t i = 1; i < records.size(); ++i) {
      if (records[i].size() != width) {
        errors.push_back({file_name_for_errors, record_lines[i], 0, "",
                          "row has " + std::to_string(records[i].size()) + " fields; expected " +
                              std::to_string(width) + " as in the header"});
      }
    }
  }
  if (!errors.empty()) return Fail(std::move(errors));
  CsvTable table;
  table.header = std::move(records[0]);
  table.rows.assign(std::make_move_iterator(records.begin() + 1),
                    std::make_move_iterator(records.end()));
  table.row_lines.assign(record_lines.begin() + 1, record_lines.end());
  return table;
}

Expected<CsvTable> ReadCsvFile(const std::string& path) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text) return Fail(std::move(text.error()));
  return ParseCsv(*text, path);
}

std::string FormatCsv(const CsvTable& table, std::string_view line_end) {
  std::string out;
  AppendRecord(table.header, line_end, &out);
  for (const std::vector<std::string>& row : table.rows) AppendRecord(row, line_end, &out);
  return out;
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::optional<double> ParseNumber(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  bool negative = false;
  std::string_view body = text;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body.empty()) return std::nullopt;
  if (EqualsIgnoringCase(body, "inf") || EqualsIgnoringCase(body, "infinity")) {
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (EqualsIgnoringCase(body, "nan")) return std::numeric_limits<double>::quiet_NaN();
  // from_chars takes neither a '+' sign nor a second sign; refuse "+-1" and "--1".
  if (body.front() == '+' || body.front() == '-') return std::nullopt;
  double value = 0.0;
  const std::from_chars_result result =
      std::from_chars(body.data(), body.data() + body.size(), value);
  if (result.ec != std::errc() || result.ptr != body.data() + body.size()) return std::nullopt;
  return negative ? -value : value;
}

}  // namespace synth

// CSV tables per RFC 4180 and numbers that survive a text round trip.
//
// Reading accepts the RFC 4180 grammar: fields separated by commas, records ended by CRLF or
// LF, fields optionally enclosed in double quotes, in which commas, line breaks and doubled
// quotes ("") stand for themselves. The first record is the header; every later record must
// have as many fields as the header (a ragged row is an error naming file:line). A leading
// UTF-8 byte-order mark is skipped, and lines that are completely empty are ignored (so a
// one-column table writes an empty field as ""). Writing quotes a field only when needed and
// ends records with LF (RFC 4180 asks for CRLF; pass "\r\n" to FormatCsv for strict output).
//
// Numbers are written in the shortest form that reads back to the identical double
// (std::to_chars), so a CSV written by synth and read again loses nothing.
#pragma once

#include "src/core/error.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // 1-based line on which rows[i] starts in the file it was read from (filled by ParseCsv;
  // may be left empty by code that builds a table to write it).
  std::vector<int> row_lines;

  // Index of the first header field equal to `name`; -1 if absent.
  int Column(std::string_view name) const;
};

// Parses CSV text. `file_name_for_errors` goes into Error::file. Reports every ragged row and
// every quoting error found in one pass; an empty input (no header) is an error.
Expected<CsvTable> ParseCsv(std::string_view text, const std::string& file_name_for_errors);

// Reads and parses a CSV file.
Expected<CsvTable> ReadCsvFile(const std::string& path);

// The table as CSV text: header, then rows, each record ended by `line_end`. A field is quoted
// when it contains a comma, a double quote, CR or LF, or when it is the only (empty) field of
// its record.
std::string FormatCsv(const CsvTable& table, std::string_view line_end = "\n");

// Shortest text that parses back to exactly `value`; "inf", "-inf" and "nan" for non-finite.
std::string FormatNumber(double value);

// Parses a decimal or scientific number, "inf"/"-inf"/"+inf"/"infinity" or "nan" (any case).
// Surrounding spaces and tabs are ignored; anything else left over makes it fail.
std::optional<double> ParseNumber(std::string_view text);

}  // namespace synth

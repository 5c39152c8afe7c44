#include "src/io/csv.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

namespace synth {
namespace {

CsvTable MakeTable() {
  CsvTable table;
  table.header = {"name", "note", "value"};
  table.rows = {{"plain", "has,comma", "1.5"},
                {"quote", "say \"hi\"", ""},
                {"newline", "line one\nline two", "-2"},
                {"crlf", "a\r\nb", " spaced "}};
  return table;
}

TEST(Csv, RoundTripsQuotesCommasAndNewlinesInFields) {
  const CsvTable table = MakeTable();
  for (const std::string_view line_end : {"\n", "\r\n"}) {
    const std::string text = FormatCsv(table, line_end);
    Expected<CsvTable> parsed = ParseCsv(text, "t.csv");
    ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
    EXPECT_EQ(parsed->header, table.header);
    EXPECT_EQ(parsed->rows, table.rows);
  }
}

TEST(Csv, QuotesOnlyWhenNeeded) {
  const std::string text = FormatCsv(MakeTable());
  EXPECT_EQ(text,
            "name,note,value\n"
            "plain,\"has,comma\",1.5\n"
            "quote,\"say \"\"hi\"\"\",\n"
            "newline,\"line one\nline two\",-2\n"
            "crlf,\"a\r\nb\", spaced \n");
}

TEST(Csv, KeepsAnEmptyFieldOfAOneColumnTable) {
  CsvTable table;
  table.header = {"only"};
  table.rows = {{""}, {"x"}};
  const std::string text = FormatCsv(table);
  EXPECT_EQ(text, "only\n\"\"\nx\n");
  Expected<CsvTable> parsed = ParseCsv(text, "t.csv");
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->rows, table.rows);
}

TEST(Csv, ReadsCrlfLfBomAndRecordsLines) {
  Expected<CsvTable> parsed = ParseCsv(
      "\xEF\xBB\xBF"
      "a,b\r\n1,\"two\nlines\"\r\n\r\n3,4",
      "t.csv");
  ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
  EXPECT_EQ(parsed->header, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(parsed->rows.size(), 2u);
  EXPECT_EQ(parsed->rows[0][1], "two\nlines");
  EXPECT_EQ(parsed->rows[1], (std::vector<std::string>{"3", "4"}));
  EXPECT_EQ(parsed->row_lines, (std::vector<int>{2, 5}));
  EXPECT_EQ(parsed->Column("b"), 1);
  EXPECT_EQ(parsed->Column("c"), -1);
}

TEST(Csv, TrailingCommaMakesAnEmptyLastField) {
  Expected<CsvTable> parsed = ParseCsv("a,b\n1,\n", "t.csv");
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->rows[0], (std::vector<std::string>{"1", ""}));
}

TEST(Csv, ReportsEveryRaggedRowWithItsLine) {
  Expected<CsvTable> parsed = ParseCsv("a,b\n1,2\n3\n\"x\ny\",5\n6,7,8\n", "bad.csv");
  ASSERT_FALSE(parsed.has_value());
  const ErrorList& errors = parsed.error();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].file, "bad.csv");
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_EQ(errors[0].message, "row has 1 fields; expected 2 as in the header");
  EXPECT_EQ(errors[1].line, 6);  // the quoted field spans lines 4 and 5
  EXPECT_EQ(errors[1].ToString(), "bad.csv:6: row has 3 fields; expected 2 as in the header");
}

TEST(Csv, ReportsAnUnterminatedQuoteWhereItOpens) {
  Expected<CsvTable> parsed = ParseCsv("a,b\n1,2\n3,\"open\n4,5\n", "bad.csv");
  ASSERT_FALSE(parsed.has_value());
  ASSERT_EQ(parsed.error().size(), 1u);
  EXPECT_EQ(parsed.error()[0].line, 3);
  EXPECT_EQ(parsed.error()[0].column, 3);
  EXPECT_NE(parsed.error()[0].message.find("never closed"), std::string::npos);
}

TEST(Csv, ReportsStrayQuotes) {
  Expected<CsvTable> parsed = ParseCsv("a,b\n\"x\"y,2\n1,ab\"c\n", "bad.csv");
  ASSERT_FALSE(parsed.has_value());
  ASSERT_EQ(parsed.error().size(), 2u);
  EXPECT_EQ(parsed.error()[0].line, 2);
  EXPECT_EQ(parsed.error()[0].column, 4);
  EXPECT_NE(parsed.error()[0].message.find("after a closing quote"), std::string::npos);
  EXPECT_EQ(parsed.error()[1].line, 3);
  EXPECT_EQ(parsed.error()[1].column, 5);
  EXPECT_NE(parsed.error()[1].message.find("unquoted field"), std::string::npos);
}

TEST(Csv, RejectsAnEmptyFile) {
  Expected<CsvTable> parsed = ParseCsv("", "empty.csv");
  ASSERT_FALSE(parsed.has_value());
  EXPECT_EQ(parsed.error()[0].file, "empty.csv");
  EXPECT_NE(parsed.error()[0].message.find("header"), std::string::npos);
}

TEST(Csv, ReadsAFileAndNamesAMissingOne) {
  const std::string path = testing::TempDir() + "/synth_csv_test.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << "x_re,x_im\n1,2\n";
  }
  Expected<CsvTable> table = ReadCsvFile(path);
  ASSERT_TRUE(table.has_value()) << ToString(table.error());
  EXPECT_EQ(table->rows[0][1], "2");
  std::filesystem::remove(path);
  Expected<CsvTable> missing = ReadCsvFile(path);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error()[0].file, path);
}

void ExpectBitExactRoundTrip(double value) {
  const std::string text = FormatNumber(value);
  std::optional<double> back = ParseNumber(text);
  ASSERT_TRUE(back.has_value()) << text;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(*back), std::bit_cast<std::uint64_t>(value)) << text;
}

TEST(CsvNumbers, RoundTripBitExactly) {
  ExpectBitExactRoundTrip(0.1 + 0.2);
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
  ExpectBitExactRoundTrip(1e-300);
  ExpectBitExactRoundTrip(std::numeric_limits<double>::denorm_min());
  ExpectBitExactRoundTrip(std::numeric_limits<double>::max());
  ExpectBitExactRoundTrip(-0.0);
  ExpectBitExactRoundTrip(M_PI);
  ExpectBitExactRoundTrip(std::numeric_limits<double>::infinity());
  ExpectBitExactRoundTrip(-std::numeric_limits<double>::infinity());
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
  EXPECT_TRUE(std::isnan(*ParseNumber("nan")));
  EXPECT_EQ(FormatNumber(2.0), "2");
  std::mt19937_64 random(7);
  for (int i = 0; i < 2000; ++i) {
    const double value = std::bit_cast<double>(random());
    if (std::isnan(value)) continue;
    ExpectBitExactRoundTrip(value);
  }
}

TEST(CsvNumbers, SurviveACsvRoundTrip) {
  const std::vector<double> values = {0.1 + 0.2, 1e-300, -1.0 / 3.0,
                                      std::numeric_limits<double>::infinity()};
  CsvTable table;
  table.header = {"v"};
  for (double value : values) table.rows.push_back({FormatNumber(value)});
  Expected<CsvTable> parsed = ParseCsv(FormatCsv(table), "t.csv");
  ASSERT_TRUE(parsed.has_value());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(*ParseNumber(parsed->rows[i][0]), values[i]);
  }
}

TEST(CsvNumbers, ParseAcceptsSignsSpacesAndInfinityAndRejectsJunk) {
  EXPECT_EQ(ParseNumber(" 2.5 "), 2.5);
  EXPECT_EQ(ParseNumber("+3"), 3.0);
  EXPECT_EQ(ParseNumber("-1e-3"), -1e-3);
  EXPECT_EQ(ParseNumber("INF"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(ParseNumber("+inf"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(ParseNumber("-Infinity"), -std::numeric_limits<double>::infinity());
  for (const char* junk : {"", " ", "abc", "1.2.3", "1e", "--1", "+-1", "1,5", "0x10", "2 3"}) {
    EXPECT_FALSE(ParseNumber(junk).has_value()) << junk;
  }
}

}  // namespace
}  // namespace synth

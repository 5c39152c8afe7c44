#include "src/io/candidate_filter.h"

#include <gtest/gtest.h>

namespace synth {
namespace {

CsvTable Linkages() {
  CsvTable t;
  t.header = {"candidate", "cognate_class", "longest_link", "grashof"};
  t.rows = {{"0", "4", "30", "crank_rocker"},
            {"1", "2", "120", "double_crank"},
            {"2", "4", "80", "crank_rocker"},
            {"3", "7", "15", "non_grashof"}};
  return t;
}

CsvTable Configurations() {
  CsvTable t;
  t.header = {"candidate", "task", "P_x"};
  for (int c = 0; c < 4; ++c) {
    for (int task = 0; task < 2; ++task) {
      t.rows.push_back({std::to_string(c), std::to_string(task), std::to_string(10 * c + task)});
    }
  }
  return t;
}

CandidateSelection Selection(std::vector<std::string> filters, std::vector<std::string> sort) {
  CandidateSelection selection;
  for (const std::string& f : filters) selection.filters.push_back(*ParseRowFilter(f));
  for (const std::string& k : sort) selection.sort.push_back(*ParseSortKey(k));
  return selection;
}

TEST(RowFilter, ParsesEachOperatorAndComparesNumbersAsNumbers) {
  const Expected<RowFilter> le = ParseRowFilter(" longest_link <= 80 ");
  ASSERT_TRUE(le.has_value());
  EXPECT_EQ(le->column, "longest_link");
  EXPECT_EQ(le->op, RowFilter::Op::kLessEqual);
  EXPECT_TRUE(le->Passes("80"));
  EXPECT_TRUE(le->Passes("9"));  // as a number, not as text ("9" > "80")
  EXPECT_FALSE(le->Passes("80.5"));
  EXPECT_FALSE(le->Passes("not a number"));
  EXPECT_EQ(ParseRowFilter("a>=1")->op, RowFilter::Op::kGreaterEqual);
  EXPECT_EQ(ParseRowFilter("a!=1")->op, RowFilter::Op::kNotEqual);
  EXPECT_EQ(ParseRowFilter("a<1")->op, RowFilter::Op::kLess);
  EXPECT_EQ(ParseRowFilter("a>1")->op, RowFilter::Op::kGreater);
  const Expected<RowFilter> text = ParseRowFilter("grashof=crank_rocker");
  ASSERT_TRUE(text.has_value());
  EXPECT_TRUE(text->Passes("crank_rocker"));
  EXPECT_FALSE(text->Passes("rocker_crank"));
  for (const char* bad : {"longest_link", "<3", "a<", "", "a ~ 3"}) {
    EXPECT_FALSE(ParseRowFilter(bad).has_value()) << bad;
  }
}

TEST(SelectCandidates, KeepsPassingRowsAndRenumbersCandidatesAndClasses) {
  const Expected<CandidateSelectionResult> result =
      SelectCandidates({{"linkages.csv", Linkages()}, {"configurations.csv", Configurations()}},
                       Selection({"longest_link<100"}, {}));
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->kept, 3);
  EXPECT_EQ(result->removed, 1);
  const CsvTable& linkages = result->tables[0].table;
  ASSERT_EQ(linkages.rows.size(), 3u);
  // Old candidates 0, 2, 3 become 0, 1, 2; classes 4, 4, 7 become 0, 0, 1.
  EXPECT_EQ(linkages.rows[1], (std::vector<std::string>{"1", "0", "80", "crank_rocker"}));
  EXPECT_EQ(linkages.rows[2], (std::vector<std::string>{"2", "1", "15", "non_grashof"}));
  const CsvTable& configurations = result->tables[1].table;
  ASSERT_EQ(configurations.rows.size(), 6u);
  EXPECT_EQ(configurations.rows[2], (std::vector<std::string>{"1", "0", "20"}));
  EXPECT_EQ(configurations.rows[5], (std::vector<std::string>{"2", "1", "31"}));
}

TEST(SelectCandidates, SortsByKeysInTurnAndMovesTheDependentRowsAlong) {
  const Expected<CandidateSelectionResult> result =
      SelectCandidates({{"linkages.csv", Linkages()}, {"configurations.csv", Configurations()}},
                       Selection({}, {"grashof", "-longest_link"}));
  ASSERT_TRUE(result.has_value());
  const CsvTable& linkages = result->tables[0].table;
  // crank_rocker (80, then 30), double_crank, non_grashof.
  EXPECT_EQ(linkages.rows[0][2], "80");
  EXPECT_EQ(linkages.rows[1][2], "30");
  EXPECT_EQ(linkages.rows[2][3], "double_crank");
  EXPECT_EQ(linkages.rows[3][3], "non_grashof");
  // The first configuration row belongs to old candidate 2 (P_x 20), now candidate 0.
  EXPECT_EQ(result->tables[1].table.rows[0], (std::vector<std::string>{"0", "0", "20"}));
}

TEST(SelectCandidates, NamesUnknownColumnsAndTablesWithoutCandidates) {
  const Expected<CandidateSelectionResult> unknown =
      SelectCandidates({{"linkages.csv", Linkages()}}, Selection({"size<3"}, {"-footprint"}));
  ASSERT_FALSE(unknown.has_value());
  ASSERT_EQ(unknown.error().size(), 2u);
  EXPECT_NE(unknown.error()[0].message.find("'size'"), std::string::npos);
  EXPECT_NE(unknown.error()[1].message.find("'footprint'"), std::string::npos);
  CsvTable no_candidate;
  no_candidate.header = {"task"};
  EXPECT_FALSE(
      SelectCandidates({{"linkages.csv", Linkages()}, {"x.csv", no_candidate}}, {}).has_value());
}

}  // namespace
}  // namespace synth

// Filters and orderings over the candidate tables of a run directory (linkages.csv and the
// tables keyed by its `candidate` column), shared by `synth rank` and the `--filter` and
// `--sort` flags of the mechanism commands, so that re-ranking a finished run and a fresh run
// with the same flags give the same rows.
//
// A filter is COLUMN OP VALUE with OP one of < <= > >= = != (for example `longest_link<100`,
// `grashof=crank_rocker`); numbers compare as numbers, other values as text. A sort key is a
// column name, ascending, or -COLUMN, descending.
#pragma once

#include "src/core/error.h"
#include "src/io/csv.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

struct RowFilter {
  enum class Op { kLess, kLessEqual, kGreater, kGreaterEqual, kEqual, kNotEqual };
  std::string column;
  Op op = Op::kEqual;
  std::string value;
  std::optional<double> number;  // `value` as a number, when it is one
  std::string text;              // as written

  // Whether `field` (a cell of `column`) passes.
  bool Passes(std::string_view field) const;
};

// Parses "COLUMN OP VALUE" (spaces around OP allowed).
Expected<RowFilter> ParseRowFilter(std::string_view text);

struct SortKey {
  std::string column;
  bool descending = false;
};

// Parses COLUMN or -COLUMN.
Expected<SortKey> ParseSortKey(std::string_view text);

struct CandidateSelection {
  std::vector<RowFilter> filters;  // a row is kept when it passes all
  std::vector<SortKey> sort;       // applied in turn (stable) after filtering; empty: keep rank
};

// A table of a run directory keyed by `candidate` (linkages.csv first).
struct CandidateTable {
  std::string file_name;
  CsvTable table;
};

struct CandidateSelectionResult {
  std::vector<CandidateTable> tables;  // linkages.csv first, renumbered
  int kept = 0;
  int removed = 0;
};

// Keeps the rows of tables[0] (linkages.csv) that pass every filter, orders them by the sort
// keys, then renumbers `candidate` from 0 (and `cognate_class`, when present, in the order of
// its first row); the other tables keep the rows of the kept candidates, renumbered alike.
// Errors name an unknown column or a table without a `candidate` column.
Expected<CandidateSelectionResult> SelectCandidates(std::vector<CandidateTable> tables,
                                                    const CandidateSelection& selection);

}  // namespace synth

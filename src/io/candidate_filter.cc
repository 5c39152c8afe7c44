#include "src/io/candidate_filter.h"

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <utility>

namespace synth {
namespace {

std::string_view Trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

Error FilterError(std::string_view key, std::string message) {
  Error error;
  error.key = std::string(key);
  error.message = std::move(message);
  return error;
}

template <typename T>
bool Compare(const T& a, RowFilter::Op op, const T& b) {
  switch (op) {
    case RowFilter::Op::kLess:
      return a < b;
    case RowFilter::Op::kLessEqual:
      return a <= b;
    case RowFilter::Op::kGreater:
      return a > b;
    case RowFilter::Op::kGreaterEqual:
      return a >= b;
    case RowFilter::Op::kEqual:
      return a == b;
    case RowFilter::Op::kNotEqual:
      return a != b;
  }
  return false;
}

// The rows of `table` whose `candidate` is kept, renumbered by `new_index`.
Expected<CsvTable> KeepCandidates(const CandidateTable& t,
                                  const std::map<std::string, int>& new_index) {
  const int column = t.table.Column("candidate");
  if (column < 0) {
    return Fail(FilterError(t.file_name, "has no 'candidate' column"));
  }
  CsvTable kept;
  kept.header = t.table.header;
  std::vector<std::pair<int, std::size_t>> order;  // (new candidate, old row)
  for (std::size_t r = 0; r < t.table.rows.size(); ++r) {
    const auto it = new_index.find(t.table.rows[r][static_cast<std::size_t>(column)]);
    if (it != new_index.end()) order.emplace_back(it->second, r);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& u, const auto& v) { return u.first < v.first; });
  for (const auto& [candidate, r] : order) {
    std::vector<std::string> row = t.table.rows[r];
    row[static_cast<std::size_t>(column)] = std::to_string(candidate);
    kept.rows.push_back(std::move(row));
  }
  return kept;
}

}  // namespace

bool RowFilter::Passes(std::string_view field) const {
  if (number) {
    const std::optional<double> cell = ParseNumber(field);
    return cell && Compare(*cell, op, *number);
  }
  return Compare(std::string(Trimmed(field)), op, value);
}

Expected<RowFilter> ParseRowFilter(std::string_view text) {
  // Two-character operators first, so that "<=" is not read as "<".
  static constexpr std::array<std::pair<std::string_view, RowFilter::Op>, 6> kOps = {
      {{"<=", RowFilter::Op::kLessEqual},
       {">=", RowFilter::Op::kGreaterEqual},
       {"!=", RowFilter::Op::kNotEqual},
       {"<", RowFilter::Op::kLess},
       {">", RowFilter::Op::kGreater},
       {"=", RowFilter::Op::kEqual}}};
  for (const auto& [symbol, op] : kOps) {
    const std::size_t at = text.find(symbol);
    if (at == std::string_view::npos) continue;
    RowFilter filter;
    filter.column = std::string(Trimmed(text.substr(0, at)));
    filter.op = op;
    filter.value = std::string(Trimmed(text.substr(at + symbol.size())));
    filter.number = ParseNumber(filter.value);
    filter.text = std::string(text);
    if (filter.column.empty() || filter.value.empty()) break;
    return filter;
  }
  return Fail(FilterError("--filter", "'" + std::string(text) +
                                          "' is not COLUMN OP VALUE with OP one of < <= > >= = "
                                          "!= (for example longest_link<100)"));
}

Expected<SortKey> ParseSortKey(std::string_view text) {
  SortKey key;
  text = Trimmed(text);
  if (!text.empty() && text.front() == '-') {
    key.descending = true;
    text.remove_prefix(1);
  }
  key.column = std::string(Trimmed(text));
  if (key.column.empty()) return Fail(FilterError("--sort", "expected COLUMN or -COLUMN"));
  return key;
}

Expected<CandidateSelectionResult> SelectCandidates(std::vector<CandidateTable> tables,
                                                    const CandidateSelection& selection) {
  if (tables.empty()) return Fail(FilterError("linkages.csv", "no candidate table"));
  const CsvTable& linkages = tables.front().table;
  ErrorList errors;
  auto column_of = [&](const std::string& name, std::string_view flag) {
    const int column = linkages.Column(name);
    if (column < 0) {
      errors.push_back(
          FilterError(flag, "no column '" + name + "' in " + tables.front().file_name));
    }
    return column;
  };
  std::vector<int> filter_columns, sort_columns;
  for (const RowFilter& f : selection.filters)
    filter_columns.push_back(column_of(f.column, "--filter"));
  for (const SortKey& k : selection.sort) sort_columns.push_back(column_of(k.column, "--sort"));
  if (linkages.Column("candidate") < 0) column_of("candidate", "linkages.csv");
  if (!errors.empty()) return Fail(std::move(errors));

  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < linkages.rows.size(); ++r) {
    bool passes = true;
    for (std::size_t f = 0; f < selection.filters.size() && passes; ++f) {
      passes = selection.filters[f].Passes(
          linkages.rows[r][static_cast<std::size_t>(filter_columns[f])]);
    }
    if (passes) rows.push_back(r);
  }
  // Stable sorts from the last key to the first make the first key the primary one.
  for (std::size_t k = selection.sort.size(); k-- > 0;) {
    const auto column = static_cast<std::size_t>(sort_columns[k]);
    const bool descending = selection.sort[k].descending;
    std::stable_sort(rows.begin(), rows.end(), [&](std::size_t u, std::size_t v) {
      const std::string& a = linkages.rows[u][column];
      const std::string& b = linkages.rows[v][column];
      const std::optional<double> x = ParseNumber(a), y = ParseNumber(b);
      if (x && y) return descending ? *x > *y : *x < *y;
      return descending ? a > b : a < b;
    });
  }
  const auto candidate_column = static_cast<std::size_t>(linkages.Column("candidate"));
  std::map<std::string, int> new_index;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    new_index[linkages.rows[rows[k]][candidate_column]] = static_cast<int>(k);
  }
  CandidateSelectionResult result;
  result.kept = static_cast<int>(rows.size());
  result.removed = static_cast<int>(linkages.rows.size() - rows.size());
  for (const CandidateTable& t : tables) {
    Expected<CsvTable> kept = KeepCandidates(t, new_index);
    if (!kept) return Fail(kept.error());
    result.tables.push_back({t.file_name, std::move(*kept)});
  }
  // Cognate classes in the order of their first row, as a run numbers them.
  CsvTable& first = result.tables.front().table;
  if (const int column = first.Column("cognate_class"); column >= 0) {
    std::map<std::string, int> renumbered;
    for (auto& row : first.rows) {
      std::string& cell = row[static_cast<std::size_t>(column)];
      const auto [it, added] = renumbered.emplace(cell, static_cast<int>(renumbered.size()));
      cell = std::to_string(it->second);
    }
  }
  return result;
}

}  // namespace synth

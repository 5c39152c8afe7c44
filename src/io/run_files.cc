#include "src/io/run_files.h"

#include "src/io/csv.h"

#include <algorithm>
#include <charconv>

namespace synth {
namespace {

void AppendEstimate(const Estimate& e, std::vector<std::string>& row) {
  if (!e.available) {
    row.insert(row.end(), {"", "", ""});
    return;
  }
  row.push_back(FormatNumber(e.value));
  row.push_back(FormatNumber(e.low));
  row.push_back(FormatNumber(e.high));
}

const char* const kEstimateColumns[] = {"lp",
                                        "lp_low",
                                        "lp_high",
                                        "chapman",
                                        "chapman_low",
                                        "chapman_high",
                                        "schnabel",
                                        "schnabel_low",
                                        "schnabel_high",
                                        "likelihood",
                                        "likelihood_low",
                                        "likelihood_high",
                                        "interval_note",
                                        "likelihood_dispersion"};

// The likelihood-ratio columns and the note: its interval ends are left empty where the
// interval is not trusted, and interval_note says why (the other intervals share the caveat).
void AppendLikelihood(const LoopEstimates& e, std::vector<std::string>& row) {
  const Estimate& l = e.likelihood;
  row.push_back(l.available ? FormatNumber(l.value) : "");
  const bool trusted = l.available && l.interval_caveat == nullptr;
  row.push_back(trusted ? FormatNumber(l.low) : "");
  row.push_back(trusted ? FormatNumber(l.high) : "");
  const char* caveat = l.interval_caveat != nullptr ? l.interval_caveat : e.chapman.interval_caveat;
  row.push_back(caveat != nullptr ? caveat : "");
  row.push_back(l.available ? FormatNumber(e.likelihood_dispersion) : "");
}

Error CsvError(const std::string& path, int line, const std::string& key, std::string message) {
  return Error{path, line, 0, key, std::move(message)};
}

bool ParseInteger(std::string_view text, std::int64_t* value) {
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

}  // namespace

std::string FormatPointsCsv(std::string_view id_column, std::span<const std::string> variables,
                            std::span<const std::int64_t> ids, std::span<const VectorXc> points,
                            std::span<const std::string> extra_names,
                            std::span<const std::vector<std::string>> extra_values) {
  CsvTable table;
  table.header.emplace_back(id_column);
  for (const std::string& v : variables) {
    table.header.push_back(v + "_re");
    table.header.push_back(v + "_im");
  }
  for (const std::string& name : extra_names) table.header.push_back(name);
  table.rows.reserve(points.size());
  for (std::size_t r = 0; r < points.size(); ++r) {
    std::vector<std::string> row;
    row.reserve(table.header.size());
    row.push_back(std::to_string(ids[r]));
    for (int i = 0; i < points[r].size(); ++i) {
      row.push_back(FormatNumber(points[r][i].real()));
      row.push_back(FormatNumber(points[r][i].imag()));
    }
    if (!extra_values.empty()) {
      for (const std::string& value : extra_values[r]) row.push_back(value);
    }
    table.rows.push_back(std::move(row));
  }
  return FormatCsv(table);
}

Expected<std::vector<VectorXc>> ReadPointsCsv(const std::string& path,
                                              std::span<const std::string> variables,
                                              std::string_view id_column,
                                              std::vector<std::int64_t>* ids) {
  Expected<CsvTable> table = ReadCsvFile(path);
  if (!table) return Fail(table.error());
  ErrorList errors;
  std::vector<int> columns;
  for (const std::string& v : variables) {
    for (const char* part : {"_re", "_im"}) {
      const int column = table->Column(v + part);
      if (column < 0) {
        errors.push_back(CsvError(
            path, 1, v + part,
            "missing column (expected <variable>_re and <variable>_im for every variable)"));
      }
      columns.push_back(column);
    }
  }
  if (!errors.empty()) return Fail(errors);
  const int id = table->Column(id_column);
  std::vector<VectorXc> points;
  for (std::size_t r = 0; r < table->rows.size(); ++r) {
    const std::vector<std::string>& row = table->rows[r];
    const int line = r < table->row_lines.size() ? table->row_lines[r] : 0;
    VectorXc x(static_cast<int>(variables.size()));
    bool ok = true;
    for (std::size_t k = 0; k < variables.size(); ++k) {
      const std::optional<double> re = ParseNumber(row[static_cast<std::size_t>(columns[2 * k])]);
      const std::optional<double> im =
          ParseNumber(row[static_cast<std::size_t>(columns[2 * k + 1])]);
      if (!re || !im) {
        errors.push_back(CsvError(path, line, variables[k], "expected numbers"));
        ok = false;
        break;
      }
      x[static_cast<int>(k)] = Complex(*re, *im);
    }
    if (!ok) continue;
    if (ids && id >= 0) {
      std::int64_t value = 0;
      if (!ParseInteger(row[static_cast<std::size_t>(id)], &value)) {
        errors.push_back(CsvError(path, line, std::string(id_column), "expected an integer"));
        continue;
      }
      ids->push_back(value);
    }
    points.push_back(std::move(x));
  }
  if (!errors.empty()) return Fail(errors);
  return points;
}

std::string FormatParametersCsv(std::span<const std::string> names, const VectorXc& values) {
  CsvTable table;
  table.header = {"name", "re", "im"};
  for (std::size_t j = 0; j < names.size(); ++j) {
    table.rows.push_back({names[j], FormatNumber(values[static_cast<int>(j)].real()),
                          FormatNumber(values[static_cast<int>(j)].imag())});
  }
  return FormatCsv(table);
}

Expected<VectorXc> ReadParametersCsv(const std::string& path, std::span<const std::string> names) {
  Expected<CsvTable> table = ReadCsvFile(path);
  if (!table) return Fail(table.error());
  const int name_col = table->Column("name");
  const int re_col = table->Column("re");
  const int im_col = table->Column("im");
  if (name_col < 0 || re_col < 0 || im_col < 0) {
    return Fail(CsvError(path, 1, "", "expected the header name,re,im"));
  }
  VectorXc values(static_cast<int>(names.size()));
  std::vector<char> seen(names.size(), 0);
  ErrorList errors;
  for (std::size_t r = 0; r < table->rows.size(); ++r) {
    const auto& row = table->rows[r];
    const int line = r < table->row_lines.size() ? table->row_lines[r] : 0;
    const std::string& name = row[static_cast<std::size_t>(name_col)];
    std::size_t index = names.size();
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (names[j] == name) index = j;
    }
    if (index == names.size()) {
      errors.push_back(CsvError(path, line, name, "not a parameter of the system"));
      continue;
    }
    const std::optional<double> re = ParseNumber(row[static_cast<std::size_t>(re_col)]);
    const std::optional<double> im = ParseNumber(row[static_cast<std::size_t>(im_col)]);
    if (!re || !im) {
      errors.push_back(CsvError(path, line, name, "expected numbers in re and im"));
      continue;
    }
    values[static_cast<int>(index)] = Complex(*re, *im);
    seen[index] = 1;
  }
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (!seen[j]) errors.push_back(CsvError(path, 0, names[j], "parameter missing"));
  }
  if (!errors.empty()) return Fail(errors);
  return values;
}

std::string FormatLoopsCsv(std::span<const LoopRecord> loops,
                           std::span<const LoopEstimates> estimates) {
  CsvTable table;
  table.header = {"loop", "started", "ended",       "recaptured",
                  "new",  "failed",  "known_after", "seconds"};
  for (const char* column : kEstimateColumns) table.header.emplace_back(column);
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const LoopRecord& l = loops[k];
    std::vector<std::string> row = {std::to_string(l.loop),        std::to_string(l.started),
                                    std::to_string(l.ended),       std::to_string(l.recaptured),
                                    std::to_string(l.new_classes), std::to_string(l.failed),
                                    std::to_string(l.known_after), FormatNumber(l.seconds)};
    AppendEstimate(estimates[k].lincoln_petersen, row);
    AppendEstimate(estimates[k].chapman, row);
    AppendEstimate(estimates[k].schnabel, row);
    AppendLikelihood(estimates[k], row);
    table.rows.push_back(std::move(row));
  }
  return FormatCsv(table);
}

std::string FormatEstimatesCsv(std::span<const std::int64_t> loop_numbers,
                               std::span<const LoopCounts> counts,
                               std::span<const LoopEstimates> estimates,
                               std::span<const double> cramer_rao_sd) {
  CsvTable table;
  table.header = {"loop", "started", "ended", "recaptured"};
  for (const char* column : kEstimateColumns) table.header.emplace_back(column);
  if (!cramer_rao_sd.empty()) table.header.emplace_back("cramer_rao_sd");
  for (std::size_t k = 0; k < counts.size(); ++k) {
    std::vector<std::string> row = {
        std::to_string(loop_numbers[k]), std::to_string(counts[k].started),
        std::to_string(counts[k].ended), std::to_string(counts[k].recaptured)};
    AppendEstimate(estimates[k].lincoln_petersen, row);
    AppendEstimate(estimates[k].chapman, row);
    AppendEstimate(estimates[k].schnabel, row);
    AppendLikelihood(estimates[k], row);
    if (!cramer_rao_sd.empty()) row.push_back(FormatNumber(cramer_rao_sd[k]));
    table.rows.push_back(std::move(row));
  }
  return FormatCsv(table);
}

Expected<std::vector<LoopCounts>> ReadLoopCounts(const std::string& path,
                                                 std::vector<std::int64_t>* loop_numbers) {
  Expected<CsvTable> table = ReadCsvFile(path);
  if (!table) return Fail(table.error());
  ErrorList errors;
  int columns[4];
  const char* names[4] = {"loop", "started", "ended", "recaptured"};
  for (int k = 0; k < 4; ++k) {
    columns[k] = table->Column(names[k]);
    if (columns[k] < 0) {
      errors.push_back(CsvError(path, 1, names[k],
                                "missing column (expected loop, started, ended, recaptured)"));
    }
  }
  if (!errors.empty()) return Fail(errors);
  const int known_column = table->Column("known_after");
  std::vector<LoopCounts> counts;
  for (std::size_t r = 0; r < table->rows.size(); ++r) {
    const auto& row = table->rows[r];
    const int line = r < table->row_lines.size() ? table->row_lines[r] : 0;
    std::int64_t values[4];
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      if (!ParseInteger(row[static_cast<std::size_t>(columns[k])], &values[k]) || values[k] < 0) {
        errors.push_back(CsvError(path, line, names[k], "expected a non-negative integer"));
        ok = false;
      }
    }
    if (!ok) continue;
    if (values[3] > std::min(values[1], values[2])) {
      errors.push_back(
          CsvError(path, line, "recaptured", "recaptured cannot exceed started or ended"));
      continue;
    }
    std::int64_t known_after = 0;  // optional: 0 stands for "not recorded"
    if (known_column >= 0 &&
        (!ParseInteger(row[static_cast<std::size_t>(known_column)], &known_after) ||
         known_after < 0)) {
      errors.push_back(CsvError(path, line, "known_after", "expected a non-negative integer"));
      continue;
    }
    if (loop_numbers) loop_numbers->push_back(values[0]);
    counts.push_back({values[1], values[2], values[3], known_after});
  }
  if (!errors.empty()) return Fail(errors);
  return counts;
}

}  // namespace synth

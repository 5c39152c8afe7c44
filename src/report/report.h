// report.html: one self-contained page about a finished mechanism run, for choosing a linkage.
//
// The page needs no network and loads nothing: its CSS, script, pictures (inline SVG) and data
// (JSON in a <script type="application/json">) are all inside it. It holds
//   - the task (tasks.yaml as run, and its points or poses);
//   - the solve in plain words: how many solutions, how they were found, what the
//     capture-recapture estimates of the total were (summary.json, the last row of loops.csv and
//     a small chart of classes known per loop), and what the certificates say;
//   - a table of every candidate of linkages.csv, sortable by clicking a column's head and
//     filtered by a text box (words match any cell; terms such as `grashof=crank_rocker` or
//     `transmission_min_deg>30` test one column), every column explained by its head's tooltip
//     and by a legend under the table;
//   - for each of the first max_drawn_candidates rows: its drawing (src/report/
//     candidate_drawing.h) and a continuous animation of its motion (src/analysis/motion.h, 60 or
//     more frames), played by the page's script, with the task markers lit as they are passed,
//     the input angle, and its defects. Clicking a table row shows that candidate.
// When the script has run without an exception it sets data-report-ready="yes" on <body>
// (the browser test waits for it).
#pragma once

#include "src/core/error.h"
#include "src/report/run_directory.h"

#include <string>

namespace synth {

struct ReportOptions {
  // Candidates (the first rows of linkages.csv) that get a drawing and an animation.
  int max_drawn_candidates = 30;
  std::string file_name = "report.html";

  bool Validate(std::string* why) const;
};

struct ReportSummary {
  std::string path;       // the file written
  int candidates = 0;     // rows of linkages.csv in the table
  int drawn = 0;          // candidates with a drawing and an animation
  std::size_t bytes = 0;  // size of the page
};

// The page for a run that has been read.
Expected<std::string> RenderReport(const RunDirectory& run, const ReportOptions& options = {},
                                   ReportSummary* summary = nullptr);

// Reads the run directory and writes DIR/<file_name> (atomically). Errors name the file that
// could not be read or written. This is what a mechanism run calls at its end.
Expected<ReportSummary> WriteReport(const std::string& run_dir, const DrawingLookup& drawings,
                                    const ReportOptions& options = {});

}  // namespace synth

// The fixed parts of report.html: its style sheet and its script (src/report/report.h).
#pragma once

#include <string_view>

namespace synth {

// CSS for the page.
std::string_view ReportStyle();

// The script: table sorting and filtering, candidate selection and the motion player. It reads
// the JSON of <script id="motion-data"> and sets data-report-ready="yes" on <body> when done.
std::string_view ReportScript();

}  // namespace synth

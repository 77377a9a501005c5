// What the command implementations share: exit statuses, number formatting, text escaping and
// the reporting of a case file's problems.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "tools/case_reader.h"

namespace smacfit {

// Exit statuses of every `smacfit` command (README).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;
inline constexpr int kExitBadInput = 2;          // bad case file or command line; nothing written
inline constexpr int kExitNotConverged = 3;      // fit: not converged; results still written
inline constexpr int kExitNumericalFailure = 4;  // NaN or runaway; nothing written

// `value` with a fixed number of decimals, e.g. fixed(8.8049, 2) = "8.80".
std::string fixed(double value, int decimals);

// The smallest of 1, 2, 5 x 10^n that is at least `raw` (a grid or tick step); 1 for raw <= 0.
double nice_step(double raw);

// Text made safe for XML, SVG and HTML: & < > " ' escaped, control characters other than tab
// and newline (not allowed in XML 1.0) replaced by spaces.
std::string xml_escape(const std::string& text);

// The first two lines of a Markdown table: the header row and its separator, one `---` cell
// per column, e.g. "| a | b |\n|---|---|\n".
std::string markdown_table_head(const std::vector<std::string>& columns);

// When the case could not be read, writes every diagnostic and a summary line to `err` and
// returns false.
bool report_case_problems(const CaseReadResult& read, const std::string& path, std::ostream& err);

}  // namespace smacfit

// Number and text formatting shared by every report: fixed decimals, grid steps, XML escaping,
// Markdown tables.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/units.h"

namespace smacfit {

// `value` with a fixed number of decimals, e.g. fixed(8.8049, 2) = "8.80"; a value that rounds to
// zero without a sign (fixed(-0.001, 2) = "0.00"): core/units.h fixed_text, the one formatter of
// every output's fixed decimals.
std::string fixed(double value, int decimals);

// The smallest of 1, 2, 5 x 10^n that is at least `raw` (a grid or tick step); 1 for raw <= 0.
double nice_step(double raw);

// Text made safe for XML, SVG and HTML: & < > " ' escaped, control characters other than tab
// and newline (not allowed in XML 1.0) replaced by spaces.
std::string xml_escape(const std::string& text);

// The first two lines of a Markdown table: the header row and its separator, one `---` cell
// per column, e.g. "| a | b |\n|---|---|\n".
std::string markdown_table_head(const std::vector<std::string>& columns);

// An SI value expressed in another unit of its dimension (e.g. lb/in for a CRASH3 A).
double in_unit(double value_si, Dimension dimension, std::string_view unit);

}  // namespace smacfit

// The last guard against a result that is not a number: every number a command writes as text
// (its printed report, Markdown, CSV, SVG and HTML) is formatted by a stream whose locale
// counts the values that are not finite, and OutputFiles::commit refuses to write anything once
// one has been (exit 4). JSON results are checked separately (first_non_finite in
// tools/cli/output_files.h): nlohmann::json formats its numbers itself.
#pragma once

namespace smacfit {

// Makes the counting locale the global one (for every stream created from now on) and that of
// std::cout and std::cerr. Called once, at the start of the program.
void install_finite_guard();

// How many values that are not finite have been formatted since the program started.
long non_finite_numbers();

// The same, formatted by the calling thread (`smacfit batch` runs cases on several threads and
// judges each case by its own numbers).
long non_finite_numbers_on_this_thread();

// Counts one, for a formatter that does not go through a stream (snprintf).
void count_non_finite();

}  // namespace smacfit

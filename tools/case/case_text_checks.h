// Checks of a case file's raw text that the YAML parser does not make: that it is UTF-8 (every
// string of the case ends up in JSON results, which must be UTF-8), and that no flow
// collection ends with a comma (YAML accepts `[1, 2,]`, JSON does not, and a stray comma is
// more often a deleted entry than an intent).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tools/case/case_reader.h"

namespace smacfit {

// The length in bytes of the valid UTF-8 sequence starting at text[i], or 0 when it is not
// valid (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence_length(const std::string& text, std::size_t i);

// The first byte that does not continue a valid UTF-8 sequence (overlong forms, surrogates and
// code points above U+10FFFF are invalid too), as a diagnostic with its line and column; none
// when the whole text is valid.
std::vector<Diagnostic> utf8_problems(const std::string& text, const std::string& file_label);

// Every comma that closes a flow sequence or map (`,]` or `,}`, with only blanks, line breaks
// or comments between), outside quoted scalars and comments.
std::vector<Diagnostic> trailing_comma_problems(const std::string& text,
                                                const std::string& file_label);

}  // namespace smacfit

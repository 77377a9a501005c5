#include "tools/case/case_text_checks.h"

#include <cstddef>
#include <cstdint>

namespace smacfit {

namespace {

Diagnostic located(const std::string& file_label, int line, int column, std::string message) {
  Diagnostic diagnostic;
  diagnostic.file = file_label;
  diagnostic.line = line;
  diagnostic.column = column;
  diagnostic.message = std::move(message);
  return diagnostic;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The start of the first line at `line_start` or after that is not a line of the block scalar
// whose opening line is indented by `block_indent` (its lines are more indented, or blank);
// `line` counts the lines skipped.
std::size_t skip_block_scalar(const std::string& text, std::size_t line_start, int block_indent,
                              int* line) {
  std::size_t j = line_start;
  while (j < text.size()) {
    std::size_t end = text.find('\n', j);
    if (end == std::string::npos) end = text.size();
    std::size_t first = j;
    while (first < end && is_blank(text[first])) ++first;
    const bool blank_line = first == end;
    if (!blank_line && static_cast<int>(first - j) <= block_indent) break;
    if (end == text.size()) return end;
    j = end + 1;
    ++*line;
  }
  return j;
}

// The index of the quote that closes the quoted scalar opened at `open` (or the end of the
// text); `line` and `line_start` follow the line breaks inside it.
std::size_t skip_quoted(const std::string& text, std::size_t open, int* line,
                        std::size_t* line_start) {
  const char quote = text[open];
  std::size_t i = open + 1;
  for (; i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++*line;
      *line_start = i + 1;
    }
    if (quote == '"' && text[i] == '\\') {
      ++i;
      continue;
    }
    if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' is an escaped quote
        continue;
      }
      break;
    }
  }
  return i;
}

// A block scalar indicator (`|` or `>` at `i`) ends its line, after optional indicators and a
// comment.
bool ends_line_as_block_indicator(const std::string& text, std::size_t i) {
  std::size_t k = i + 1;
  while (k < text.size() &&
         (text[k] == '+' || text[k] == '-' || (text[k] >= '1' && text[k] <= '9'))) {
    ++k;
  }
  while (k < text.size() && is_blank(text[k])) ++k;
  return k == text.size() || text[k] == '\n' || text[k] == '#';
}

}  // namespace

std::size_t utf8_sequence_length(const std::string& text, std::size_t i) {
  const auto byte = [&text](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80;  // range of the first continuation byte
  unsigned char high = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;   // overlong
    if (lead == 0xED) high = 0x9F;  // surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;   // overlong
    if (lead == 0xF4) high = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

std::vector<Diagnostic> utf8_problems(const std::string& text, const std::string& file_label) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) {
      const unsigned byte = static_cast<unsigned char>(text[i]);
      static constexpr char kHex[] = "0123456789ABCDEF";
      const std::string hex = {kHex[byte >> 4], kHex[byte & 0x0F]};
      return {located(file_label, line, column,
                      "the file is not valid UTF-8 (byte 0x" + hex +
                          " here); save it as UTF-8: every text of a case goes into the results")};
    }
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += length;
  }
  return {};
}

std::vector<Diagnostic> trailing_comma_problems(const std::string& text,
                                                const std::string& file_label) {
  std::vector<Diagnostic> problems;
  int depth = 0;  // open flow collections
  int line = 1;   // of text[i]
  std::size_t line_start = 0;
  char previous = '\n';         // the last significant character outside comments, on any line
  bool line_has_token = false;  // something other than blanks before i on this line
  int comma_line = 0;           // the last comma, while it is the last significant character
  int comma_column = 0;
  // Block scalars (`|`, `>`): their lines are text, skipped while more indented than the line
  // that opened them.
  bool block_opened = false;
  int block_indent = -1;

  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      line_has_token = false;
      // Skip the lines of a block scalar opened on the line just ended.
      if (block_opened) {
        block_opened = false;
        line_start = skip_block_scalar(text, line_start, block_indent, &line);
        i = line_start - 1;  // the loop's ++i lands on the first line after the scalar
      }
      continue;
    }
    if (is_blank(c)) continue;
    const int column = static_cast<int>(i - line_start) + 1;
    // A comment: '#' at the start of a line or after a blank.
    if (c == '#' && (i == 0 || is_blank(text[i - 1]) || text[i - 1] == '\n')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    // A quoted scalar starts where a token may start.
    const bool token_start = !line_has_token || previous == ':' || previous == '-' ||
                             previous == '[' || previous == '{' || previous == ',' ||
                             previous == '?';
    if ((c == '"' || c == '\'') && token_start) {
      i = skip_quoted(text, i, &line, &line_start);
      previous = c;
      line_has_token = true;
      comma_line = 0;
      continue;
    }
    if ((c == '[' || c == '{') && token_start) {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      if (comma_line > 0) {
        problems.push_back(located(file_label, comma_line, comma_column,
                                   std::string("a comma before the closing '") + c +
                                       "': remove it (or give the missing entry)"));
      }
      --depth;
    } else if (c == ',' && depth > 0) {
      if (previous == '[' || previous == '{' || previous == ',') {
        problems.push_back(
            located(file_label, line, column, "an empty entry (a comma with nothing before it)"));
      }
    } else if ((c == '|' || c == '>') && depth == 0 && token_start && line_has_token) {
      if (ends_line_as_block_indicator(text, i)) {
        std::size_t first = line_start;
        while (first < text.size() && is_blank(text[first])) ++first;
        block_indent = static_cast<int>(first - line_start);
        block_opened = true;
        while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
        continue;
      }
    }
    comma_line = c == ',' && depth > 0 ? line : 0;
    comma_column = column;
    previous = c;
    line_has_token = true;
  }
  return problems;
}

}  // namespace smacfit

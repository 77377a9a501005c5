// Reading a file a user names (a case, a manifest, a saved result) at a bounded cost, and
// showing what the case reader has not checked (a file name, a directory) safely.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace smacfit {

// Text made safe for a terminal and a Markdown file, for what the case reader has not checked
// (a file name from the command line or a directory): each control character (U+0000 to
// U+001F, DEL) and each byte that is not part of valid UTF-8 shown as `\xNN`, each C1 control
// (U+0080 to U+009F) as `\u00NN`; an ESC would otherwise start a terminal command.
std::string printable(const std::string& text);

// 20971520 -> "20,971,520".
std::string grouped_digits(std::uintmax_t value);

// What a file that is not a regular one is ("a directory", "a pipe", ...), from its st_mode.
std::string_view file_kind(mode_t mode);

// What reading a file a user names (a case, a manifest, a saved result) at a bounded cost found:
// read_bounded_file.
struct BoundedFile {
  enum class Problem { None, CannotOpen, CannotRead, NotRegular, TooLarge };
  Problem problem = Problem::None;
  std::string bytes;        // the file (None): at most max_bytes + 1 bytes, as it may grow
  std::uintmax_t size = 0;  // TooLarge: the file's size
  std::string detail;       // the system's message (CannotOpen, CannotRead), the kind (NotRegular)
};

// Opens `path` without blocking (a FIFO would wait for a writer for ever) and takes its kind
// and size from the open file, so that nothing changes between the check and the read: anything
// but a regular file is refused, one larger than `max_bytes` refused unread; the rest is read,
// to at most max_bytes + 1 bytes (the caller refuses what has grown past the limit).
BoundedFile read_bounded_file(const std::string& path, std::uintmax_t max_bytes);

// Levenshtein distance, for "did you mean" hints on misspelled keys and commands.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace smacfit

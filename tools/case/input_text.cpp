#include "tools/case/input_text.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <system_error>
#include <vector>

#include "tools/case/case_text_checks.h"

namespace smacfit {

std::string grouped_digits(std::uintmax_t value) {
  std::string digits = std::to_string(value);
  for (std::size_t at = digits.size(); at > 3; at -= 3) digits.insert(at - 3, ",");
  return digits;
}

std::string_view file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

std::string printable(const std::string& text) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const auto escaped = [](const char* prefix, unsigned value) {
    return std::string(prefix) + kHex[(value >> 4) & 0x0F] + kHex[value & 0x0F];
  };
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0 || byte < 0x20 || byte == 0x7F) {
      out += escaped("\\x", byte);
      i += 1;
      continue;
    }
    const auto second = length == 2 ? static_cast<unsigned char>(text[i + 1]) : 0u;
    if (byte == 0xC2 && second <= 0x9F) {  // U+0080 to U+009F
      out += escaped("\\u00", second);
    } else {
      out.append(text, i, length);
    }
    i += length;
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace {

// Closes the descriptor when the reading ends, however it ends.
struct FileDescriptor {
  explicit FileDescriptor(int open_descriptor) : descriptor(open_descriptor) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() { ::close(descriptor); }
  int descriptor;
};

}  // namespace

BoundedFile read_bounded_file(const std::string& path, std::uintmax_t max_bytes) {
  BoundedFile file;
  const auto fail = [&file](BoundedFile::Problem problem) {
    file.problem = problem;
    file.detail = std::error_code(errno, std::generic_category()).message();
    return file;
  };
  const int descriptor = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (descriptor < 0) return fail(BoundedFile::Problem::CannotOpen);
  const FileDescriptor open_file{descriptor};
  struct stat status {};
  if (::fstat(open_file.descriptor, &status) != 0) return fail(BoundedFile::Problem::CannotRead);
  if (!S_ISREG(status.st_mode)) {
    file.problem = BoundedFile::Problem::NotRegular;
    file.detail = file_kind(status.st_mode);
    return file;
  }
  if (static_cast<std::uintmax_t>(status.st_size) > max_bytes) {
    file.problem = BoundedFile::Problem::TooLarge;
    file.size = static_cast<std::uintmax_t>(status.st_size);
    return file;
  }
  char buffer[1 << 16];
  while (file.bytes.size() <= max_bytes) {
    const ssize_t got = ::read(open_file.descriptor, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return fail(BoundedFile::Problem::CannotRead);
    if (got == 0) break;
    file.bytes.append(buffer, static_cast<std::size_t>(got));
  }
  return file;
}

}  // namespace smacfit

#include "tools/cli/output_targets.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <system_error>

#include "tools/case/input_text.h"

namespace smacfit {

namespace {

namespace fs = std::filesystem;

// The links followed from an output to its file: Linux's own limit (MAXSYMLINKS), past which
// the system reports ELOOP.
constexpr int kMaxLinks = 40;

std::string system_text(int error) {
  return std::error_code(error, std::generic_category()).message();
}

OutputTarget refused(std::string problem) {
  OutputTarget target;
  target.problem = std::move(problem);
  return target;
}

OutputTarget target_of_kind(OutputTarget::Kind kind, const fs::path& path) {
  OutputTarget target;
  target.kind = kind;
  target.path = path.string();
  return target;
}

// A path whose last part is no name (`a/`, `.`, `..`): it can only be a folder.
OutputTarget folder_path(const std::string& path) {
  std::error_code error;
  return refused(fs::is_directory(path, error) ? "is a folder, not a file"
                                               : "names a folder (it ends in '/'), not a file");
}

// The folder an output is to be created in, with its links resolved; false (errno set) when
// it cannot be.
bool real_folder(const fs::path& folder, std::string* resolved) {
  char* real = realpath(folder.c_str(), nullptr);
  if (real == nullptr) return false;
  *resolved = real;
  std::free(real);
  return true;
}

OutputTarget missing_folder(const fs::path& folder, int error, bool through_link,
                            const fs::path& link_target) {
  const std::string shown = printable(folder.string());
  std::string why;
  if (error == ENOENT) {
    why = through_link ? "it is a symbolic link to " + printable(link_target.string()) +
                             ", whose folder " + shown + " does not exist"
                       : "the folder " + shown + " does not exist";
  } else if (error == ENOTDIR) {
    why = shown + " is not a folder";
  } else {
    why = shown + ": " + system_text(error);
  }
  return refused("cannot create the file: " + why);
}

// A process's open descriptor, as realpath spells /proc/self/fd/N, /proc/thread-self/fd/N and
// /dev/fd/N: the process and N.
struct DescriptorName {
  long process = 0;
  int number = 0;
};

std::optional<DescriptorName> descriptor_name(const std::string& folder, const std::string& name) {
  static const std::regex kDescriptorFolder(R"(/proc/([0-9]{1,18})(/task/[0-9]{1,18})?/fd)");
  std::smatch match;
  if (!std::regex_match(folder, match, kDescriptorFolder)) return std::nullopt;
  if (name.empty() || name.size() > 9 ||
      name.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  return DescriptorName{std::stol(match[1].str()), std::stoi(name)};
}

OutputTarget own_descriptor(int number) {
  const std::string named = "names the file descriptor " + std::to_string(number);
  const int flags = fcntl(number, F_GETFL);
  if (flags < 0) return refused(named + ", which is not open");
  if ((flags & O_ACCMODE) == O_RDONLY) return refused(named + ", which is open only for reading");
  OutputTarget target;
  target.kind = OutputTarget::Kind::Stream;
  target.descriptor = number;
  return target;
}

// What an output that exists (and is not a link) is written as.
OutputTarget existing_target(const fs::path& at, mode_t mode) {
  if (S_ISREG(mode)) return target_of_kind(OutputTarget::Kind::File, at);
  if (S_ISDIR(mode)) return refused("is a folder, not a file");
  if (S_ISSOCK(mode)) return refused("is a socket, not a file");
  return target_of_kind(OutputTarget::Kind::Stream, at);  // a device, a FIFO
}

bool read_link(const fs::path& link, std::string* target) {
  std::string buffer(PATH_MAX, '\0');
  const ssize_t length = readlink(link.c_str(), buffer.data(), buffer.size());
  if (length < 0) return false;
  buffer.resize(static_cast<std::size_t>(length));
  *target = std::move(buffer);
  return true;
}

std::mutex g_prepared_mutex;
std::map<std::string, int> g_prepared_streams;  // an output's path as given, its descriptor

}  // namespace

OutputTarget resolve_output(const std::string& path) {
  if (path.empty()) return refused("an empty path");
  fs::path current(path);
  for (int links = 0; links <= kMaxLinks; ++links) {
    const std::string name = current.filename().string();
    if (name.empty() || name == "." || name == "..") return folder_path(current.string());
    const fs::path folder = current.has_parent_path() ? current.parent_path() : fs::path(".");
    std::string resolved_folder;
    if (!real_folder(folder, &resolved_folder)) {
      return missing_folder(folder, errno, links > 0, current);
    }
    if (const std::optional<DescriptorName> named = descriptor_name(resolved_folder, name)) {
      if (named->process == static_cast<long>(getpid())) return own_descriptor(named->number);
      // Another process's descriptor: written through, after what it holds.
      OutputTarget target = target_of_kind(OutputTarget::Kind::Stream, current);
      target.append = true;
      return target;
    }
    const fs::path at = fs::path(resolved_folder) / name;
    struct stat status {};
    if (lstat(at.c_str(), &status) != 0) {
      if (errno == ENOENT) return target_of_kind(OutputTarget::Kind::File, at);  // created there
      return refused("cannot create the file: " + system_text(errno));
    }
    if (!S_ISLNK(status.st_mode)) return existing_target(at, status.st_mode);
    std::string link_target;
    if (!read_link(at, &link_target)) {
      return refused("cannot read the symbolic link: " + system_text(errno));
    }
    current = fs::path(link_target).is_absolute() ? fs::path(link_target)
                                                  : fs::path(resolved_folder) / link_target;
  }
  return refused("cannot follow its symbolic links: " + system_text(ELOOP));
}

int open_output_stream(const OutputTarget& target, std::string* problem) {
  if (target.descriptor >= 0) {
    const int duplicate = fcntl(target.descriptor, F_DUPFD_CLOEXEC, 0);
    if (duplicate < 0) *problem = "cannot write through the file descriptor: " + system_text(errno);
    return duplicate;
  }
  // Without O_NONBLOCK, opening a FIFO waits for a reader, for ever if none comes.
  const int flags = O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC | (target.append ? O_APPEND : 0);
  const int descriptor = open(target.path.c_str(), flags);
  if (descriptor < 0) {
    const int error = errno;
    struct stat status {};
    const bool fifo = stat(target.path.c_str(), &status) == 0 && S_ISFIFO(status.st_mode);
    *problem = error == ENXIO && fifo ? "a FIFO that no process reads"
                                      : "cannot open the file: " + system_text(error);
    return -1;
  }
  // Written to as any file is: each write waits until the reader has taken it.
  const int status_flags = fcntl(descriptor, F_GETFL);
  if (status_flags < 0 || fcntl(descriptor, F_SETFL, status_flags & ~O_NONBLOCK) != 0) {
    *problem = "cannot open the file: " + system_text(errno);
    close(descriptor);
    return -1;
  }
  return descriptor;
}

std::vector<std::string> prepare_outputs(const std::vector<NamedPath>& outputs) {
  std::vector<std::string> problems;
  for (const NamedPath& output : outputs) {
    if (output.path.empty()) {
      problems.push_back(output.option + ": an empty path");
      continue;
    }
    const std::string shown = output.option + " " + printable(output.path) + ": ";
    const OutputTarget target = resolve_output(output.path);
    if (target.kind == OutputTarget::Kind::Refused) {
      problems.push_back(shown + target.problem);
      continue;
    }
    if (target.kind != OutputTarget::Kind::Stream) continue;
    std::string problem;
    const int descriptor = open_output_stream(target, &problem);
    if (descriptor < 0) {
      problems.push_back(shown + problem);
      continue;
    }
    const std::lock_guard<std::mutex> lock(g_prepared_mutex);
    // One path given twice (a device may take several outputs): the second opens its own.
    if (!g_prepared_streams.emplace(output.path, descriptor).second) close(descriptor);
  }
  return problems;
}

int take_prepared_stream(const std::string& path) {
  const std::lock_guard<std::mutex> lock(g_prepared_mutex);
  const auto at = g_prepared_streams.find(path);
  if (at == g_prepared_streams.end()) return -1;
  const int descriptor = at->second;
  g_prepared_streams.erase(at);
  return descriptor;
}

}  // namespace smacfit

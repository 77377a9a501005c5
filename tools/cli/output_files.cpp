#include "tools/cli/output_files.h"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <system_error>

#include "tools/case/input_text.h"
#include "tools/cli/cli_support.h"
#include "tools/report/finite_guard.h"

namespace smacfit {

namespace {

// The temporary files of the commit in progress, for the signal handler: fixed storage, as a
// handler may not allocate. A slot is in use while its flag is set.
constexpr std::size_t kMaxTemporaries = 1024;  // `smacfit batch --jobs 256`: 3 files a case
constexpr std::size_t kMaxPathBytes = 4096;
std::array<std::array<char, kMaxPathBytes>, kMaxTemporaries> g_temporary_paths;
std::array<volatile sig_atomic_t, kMaxTemporaries> g_temporary_used{};
// Commits may run on several threads at once (`smacfit batch --jobs`): the slots are taken and
// given back under this lock (the signal handler only reads them).
std::mutex g_temporary_mutex;

// Signals that end the program are held back while the registry changes and while the
// finished files are renamed, so that a file is never both renamed and removed, and an
// interrupt during the renames lets them complete.
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t held;
    sigemptyset(&held);
    sigaddset(&held, SIGINT);
    sigaddset(&held, SIGTERM);
    sigaddset(&held, SIGHUP);
    sigprocmask(SIG_BLOCK, &held, &previous_);
  }
  ~SignalsHeld() { sigprocmask(SIG_SETMASK, &previous_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t previous_;
};

extern "C" void remove_temporaries_and_exit(int signal_number) {
  for (std::size_t i = 0; i < kMaxTemporaries; ++i) {
    if (g_temporary_used[i]) unlink(g_temporary_paths[i].data());
  }
  std::signal(signal_number, SIG_DFL);
  raise(signal_number);
}

// The name of a temporary file beside `destination`: hidden, with a unique suffix, and within
// the system's limit on a name (a destination named close to the limit keeps a shorter prefix).
std::string temporary_name(const std::filesystem::path& destination) {
  constexpr std::size_t kMaxNameBytes = 255;  // NAME_MAX of Linux file systems
  const std::string suffix = ".smacfit-XXXXXX";
  std::string base = destination.filename().string();
  const std::size_t room = kMaxNameBytes - suffix.size() - 1;
  if (base.size() > room) base.resize(room);
  return "." + base + suffix;
}

// A temporary file of a unique name beside `path`, registered for the signal handler.
class Temporary {
 public:
  Temporary() = default;
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;

  // Creates the file; false (errno set) when it cannot.
  bool create(const std::string& path) {
    const std::filesystem::path destination(path);
    const std::filesystem::path directory =
        destination.has_parent_path() ? destination.parent_path() : std::filesystem::path(".");
    const std::string name = (directory / temporary_name(destination)).string();
    if (name.size() >= kMaxPathBytes) {
      errno = ENAMETOOLONG;
      return false;
    }
    SignalsHeld held;
    const std::lock_guard<std::mutex> lock(g_temporary_mutex);
    for (std::size_t i = 0; i < kMaxTemporaries; ++i) {
      if (g_temporary_used[i]) continue;
      std::memcpy(g_temporary_paths[i].data(), name.c_str(), name.size() + 1);
      fd_ = mkstemp(g_temporary_paths[i].data());
      if (fd_ < 0) return false;
      slot_ = static_cast<int>(i);
      g_temporary_used[i] = 1;
      return true;
    }
    errno = EMFILE;
    return false;
  }

  int fd() const { return fd_; }
  const char* name() const { return g_temporary_paths[static_cast<std::size_t>(slot_)].data(); }

  // Closes the descriptor; false (errno set) when the close reports an error.
  bool close_file() {
    const int fd = fd_;
    fd_ = -1;
    return fd < 0 || ::close(fd) == 0;
  }

  // Renames the file over `path` (with signals held by the caller); false (errno set) if not.
  bool rename_to(const std::string& path) {
    if (std::rename(name(), path.c_str()) != 0) return false;
    const std::lock_guard<std::mutex> lock(g_temporary_mutex);
    g_temporary_used[static_cast<std::size_t>(slot_)] = 0;
    slot_ = -1;
    return true;
  }

  ~Temporary() {
    if (fd_ >= 0) ::close(fd_);
    if (slot_ < 0) return;
    SignalsHeld held;
    const std::lock_guard<std::mutex> lock(g_temporary_mutex);
    unlink(name());
    g_temporary_used[static_cast<std::size_t>(slot_)] = 0;
  }

 private:
  int fd_ = -1;
  int slot_ = -1;
};

// Writes all of `contents` to `fd`; false (errno set) on an error. A descriptor shared with
// the caller's shell may be non-blocking: a full one is waited on.
bool write_all(int fd, const std::string& contents) {
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t written = ::write(fd, contents.data() + done, contents.size() - done);
    if (written < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        pollfd ready{fd, POLLOUT, 0};
        if (poll(&ready, 1, -1) >= 0 || errno == EINTR) continue;
      }
      return false;
    }
    done += static_cast<std::size_t>(written);
  }
  return true;
}

// While a stream is written, a reader that went away fails the write (EPIPE) instead of ending
// the program with SIGPIPE, which would leave the temporary files behind: SIGPIPE is held on
// this thread, and the one a failed write raised is taken before it is let through again.
class BrokenPipeIsAnError {
 public:
  BrokenPipeIsAnError() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &previous_);
  }
  ~BrokenPipeIsAnError() {
    sigset_t pending;
    if (!sigismember(&previous_, SIGPIPE) && sigpending(&pending) == 0 &&
        sigismember(&pending, SIGPIPE)) {
      const timespec now{0, 0};
      sigtimedwait(&pipe_, nullptr, &now);
    }
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  BrokenPipeIsAnError(const BrokenPipeIsAnError&) = delete;
  BrokenPipeIsAnError& operator=(const BrokenPipeIsAnError&) = delete;

 private:
  sigset_t pipe_;
  sigset_t previous_;
};

std::string system_message(const std::string& path, const char* what) {
  return printable(path) + ": cannot " + what + ": " +
         std::error_code(errno, std::generic_category()).message();
}

mode_t creation_mode() {
  const mode_t mask = umask(0);
  umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

void find_non_finite(const nlohmann::json& value, const std::string& pointer, std::string* where) {
  if (!where->empty()) return;
  if (value.is_number_float()) {
    if (!std::isfinite(value.get<double>())) *where = pointer.empty() ? "/" : pointer;
  } else if (value.is_object()) {
    for (const auto& [key, item] : value.items()) find_non_finite(item, pointer + "/" + key, where);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      find_non_finite(value[i], pointer + "/" + std::to_string(i), where);
    }
  }
}

// Which file a path names, as far as the system can tell: the file there, or the path it
// would be created at.
struct FileIdentity {
  std::optional<FileId> id;
  std::string resolved;  // the absolute path with its existing links resolved
};

FileIdentity identify(const std::string& path) {
  FileIdentity identity;
  identity.id = file_id(path);
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(path, error);
  identity.resolved = std::filesystem::weakly_canonical(absolute, error).string();
  if (error) identity.resolved = absolute.lexically_normal().string();
  return identity;
}

std::optional<FileId> id_of(const struct stat& status) {
  return FileId{status.st_dev, status.st_ino, S_ISCHR(status.st_mode)};
}

// An output as it will be written: the file a link names, the file a descriptor is open on.
FileIdentity identify_output(const std::string& path) {
  const OutputTarget target = resolve_output(path);
  if (target.kind == OutputTarget::Kind::Refused) return identify(path);
  FileIdentity identity;
  struct stat status {};
  if (target.descriptor >= 0) {
    if (fstat(target.descriptor, &status) == 0) identity.id = id_of(status);
    identity.resolved = "descriptor " + std::to_string(target.descriptor);
  } else {
    if (stat(target.path.c_str(), &status) == 0) identity.id = id_of(status);
    identity.resolved = target.path;
  }
  return identity;
}

bool same_file(const FileIdentity& a, const FileIdentity& b) {
  if (a.id && b.id) return *a.id == *b.id;
  return !a.id && !b.id && a.resolved == b.resolved;
}

// One output on its way: its target, and the temporary file to rename over it (a file) or the
// descriptor to write it through (a stream).
struct Pending {
  Pending() = default;
  Pending(const Pending&) = delete;
  Pending& operator=(const Pending&) = delete;
  ~Pending() {
    if (stream >= 0) ::close(stream);
  }
  OutputTarget target;
  Temporary temporary;
  int stream = -1;
};

// Resolves an output and, for a file, writes its temporary file; for a stream, opens it (or
// takes the descriptor the command's check opened). The problem, or empty.
std::string stage(const std::string& path, const std::string& contents, mode_t mode,
                  Pending* pending) {
  if (const int prepared = take_prepared_stream(path); prepared >= 0) {
    pending->target.kind = OutputTarget::Kind::Stream;
    pending->stream = prepared;
    return "";
  }
  pending->target = resolve_output(path);
  switch (pending->target.kind) {
    case OutputTarget::Kind::Refused:
      return printable(path) + ": " + pending->target.problem;
    case OutputTarget::Kind::Stream: {
      std::string problem;
      pending->stream = open_output_stream(pending->target, &problem);
      return pending->stream < 0 ? printable(path) + ": " + problem : "";
    }
    case OutputTarget::Kind::File:
      break;
  }
  Temporary& temporary = pending->temporary;
  if (!temporary.create(pending->target.path)) return system_message(path, "create the file");
  if (!write_all(temporary.fd(), contents) || fchmod(temporary.fd(), mode) != 0 ||
      fsync(temporary.fd()) != 0 || !temporary.close_file()) {
    return system_message(path, "write the file");
  }
  return "";
}

// Writes a stream output through; the problem, or empty. fsync of a device or a pipe may be
// unsupported; a write error shows at the write.
std::string write_stream(const std::string& path, const std::string& contents, Pending* pending) {
  if (pending->stream < 0) return "";
  const int fd = pending->stream;
  pending->stream = -1;
  const bool written =
      write_all(fd, contents) && (fsync(fd) == 0 || errno == EINVAL || errno == ENOTSUP);
  if (::close(fd) != 0 || !written) return system_message(path, "write the file");
  return "";
}

}  // namespace

std::optional<FileId> file_id(const std::string& path) {
  struct stat status {};
  if (stat(path.c_str(), &status) != 0) return std::nullopt;
  return id_of(status);
}

bool output_would_replace(const std::string& output, const std::string& input) {
  const FileIdentity input_id = identify(input);
  return input_id.id && same_file(identify_output(output), input_id);
}

std::vector<std::string> output_path_problems(const std::vector<NamedPath>& inputs,
                                              const std::vector<NamedPath>& outputs) {
  std::vector<std::string> problems;
  std::vector<FileIdentity> input_ids;
  for (const NamedPath& input : inputs) input_ids.push_back(identify(input.path));
  std::vector<FileIdentity> output_ids;
  for (const NamedPath& output : outputs) output_ids.push_back(identify_output(output.path));
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    const NamedPath& output = outputs[o];
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (!input_ids[i].id || !same_file(output_ids[o], input_ids[i])) continue;
      problems.push_back(output.option + " " + printable(output.path) + ": is the " +
                         inputs[i].option + " " + printable(inputs[i].path) +
                         ", which this command reads; an input is never overwritten");
    }
    if (output_ids[o].id && output_ids[o].id->character_device) continue;
    for (std::size_t earlier = 0; earlier < o; ++earlier) {
      if (!same_file(output_ids[o], output_ids[earlier])) continue;
      problems.push_back(output.option + " " + printable(output.path) + ": is the same file as " +
                         outputs[earlier].option + " " + printable(outputs[earlier].path) +
                         "; each output needs a file of its own");
    }
  }
  return problems;
}

std::string first_non_finite(const nlohmann::json& value) {
  std::string where;
  find_non_finite(value, "", &where);
  return where;
}

void OutputFiles::add(std::string path, std::string contents) {
  files_.push_back({std::move(path), std::move(contents)});
}

void OutputFiles::add_json(std::string path, const nlohmann::json& value, int indent) {
  check_json(value, path);
  add(std::move(path),
      value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

void OutputFiles::check_json(const nlohmann::json& value, const std::string& what) {
  if (!non_finite_.empty()) return;
  const std::string where = first_non_finite(value);
  if (!where.empty()) non_finite_ = what + " at " + where;
}

int OutputFiles::commit(std::ostream& out, std::ostream& err) const {
  const bool non_finite_text = thread_baseline_
                                   ? non_finite_numbers_on_this_thread() > *thread_baseline_
                                   : non_finite_numbers() > 0;
  if (!non_finite_.empty() || non_finite_text) {
    err << "smacfit: numerical failure: a result is not a finite number (inf or nan)";
    if (!non_finite_.empty()) err << ", in " << non_finite_;
    err << "; nothing was written\n";
    return kExitNumericalFailure;
  }
  std::vector<NamedPath> destinations;
  for (const File& file : files_) destinations.push_back({"output", file.path});
  if (const std::vector<std::string> clashes = output_path_problems({}, destinations);
      !clashes.empty()) {
    err << "smacfit: " << clashes.front() << "; nothing was written\n";
    return kExitBadInput;
  }
  const mode_t mode = creation_mode();
  std::vector<Pending> pending(files_.size());
  std::string error;
  for (std::size_t i = 0; i < files_.size() && error.empty(); ++i) {
    error = stage(files_[i].path, files_[i].contents, mode, &pending[i]);
  }
  if (error.empty()) {
    const BrokenPipeIsAnError held;
    for (std::size_t i = 0; i < files_.size() && error.empty(); ++i) {
      error = write_stream(files_[i].path, files_[i].contents, &pending[i]);
    }
  }
  if (!error.empty()) {
    err << "smacfit: " << error << "; nothing was written\n";
    return kExitBadInput;  // the temporaries are removed as they go out of scope
  }
  {
    SignalsHeld held;
    for (std::size_t i = 0; i < files_.size(); ++i) {
      if (pending[i].target.kind == OutputTarget::Kind::File &&
          !pending[i].temporary.rename_to(pending[i].target.path)) {
        err << "smacfit: " << system_message(files_[i].path, "replace the file") << '\n';
        return kExitBadInput;
      }
    }
  }
  out << stdout_text_ << std::flush;
  return kExitOk;
}

void install_output_signal_handlers() {
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    // A signal the program was started with ignored (a background job) stays ignored.
    struct sigaction current {};
    if (sigaction(signal_number, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) {
      continue;
    }
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_exit;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace smacfit

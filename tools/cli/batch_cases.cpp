// The cases of `smacfit batch`: its inputs (directories, globs, case files) and its manifest,
// every problem located, before anything runs (tools/cli/batch.md, "Inputs").
#include <fcntl.h>
#include <glob.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <system_error>
#include <utility>

#include "core/limits.h"
#include "fit/fit_spec.h"
#include "fit/fitter.h"
#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"
#include "tools/cli/batch_command.h"
#include "tools/cli/batch_files.h"

namespace smacfit {

namespace {

namespace fs = std::filesystem;

bool is_case_file(const fs::path& path) {
  const std::string extension = path.extension().string();
  return extension == ".yaml" || extension == ".yml" || extension == ".json";
}

// A name that is safe as the base of a file name in the output directory.
bool is_safe_name(const std::string& name) {
  if (name.empty() || name.front() == '.' || name.size() > 200) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
  });
}

std::string reserved_name_message(const std::string& name) {
  return "its results would be named \"" + name +
         "\", which the batch's own summary.json, summary.csv and index.html need (in any letter "
         "case)";
}

// What a directory's or a glob's entry named like a case is when it is not a regular file (a
// FIFO, a directory, a link to nothing or to a device), or empty when it is one: such an entry
// is an error, not skipped, so that no case drops out of a study unseen.
std::string not_a_case_file(const fs::path& path) {
  const auto system_text = [] { return std::error_code(errno, std::generic_category()).message(); };
  struct stat status {};
  if (lstat(path.c_str(), &status) != 0) return "cannot be read: " + system_text();
  std::string link;
  if (S_ISLNK(status.st_mode)) {
    std::error_code error;
    link = "a symbolic link to " + fs::read_symlink(path, error).string();
    if (stat(path.c_str(), &status) != 0) {
      return link + ", which " +
             (errno == ENOENT ? std::string("does not exist") : "cannot be read: " + system_text());
    }
  }
  if (S_ISREG(status.st_mode)) return "";
  const std::string kind(file_kind(status.st_mode));
  return (link.empty() ? kind : link + ", which is " + kind) + ", not a case file";
}

// The files of one command-line input, sorted by name.
std::vector<std::string> expand_input(const std::string& input,
                                      std::vector<std::string>* problems) {
  std::vector<std::string> paths;
  std::error_code error;
  if (is_glob_pattern(input)) {
    const std::size_t problems_before = problems->size();
    glob_t matches{};
    if (glob(input.c_str(), 0, nullptr, &matches) == 0) {
      for (std::size_t i = 0; i < matches.gl_pathc; ++i) {
        const fs::path path(matches.gl_pathv[i]);
        if (fs::is_regular_file(path, error)) {
          paths.push_back(path.string());
        } else if (is_case_file(path)) {
          problems->push_back(path.string() + ": " + not_a_case_file(path));
        }
      }
    }
    globfree(&matches);
    if (paths.empty() && problems->size() == problems_before) {
      problems->push_back(input + ": no case file matches this pattern");
    }
  } else if (fs::is_directory(input, error)) {
    std::vector<fs::path> entries;
    for (const fs::directory_entry& entry : fs::directory_iterator(input, error)) {
      if (is_case_file(entry.path())) entries.push_back(entry.path());
    }
    std::sort(entries.begin(), entries.end());
    const std::size_t problems_before = problems->size();
    for (const fs::path& entry : entries) {
      if (const std::string kind = not_a_case_file(entry); kind.empty()) {
        paths.push_back(entry.string());
      } else {
        problems->push_back(entry.string() + ": " + kind);
      }
    }
    if (paths.empty() && problems->size() == problems_before) {
      problems->push_back(input + ": no .yaml, .yml or .json case file here");
    }
  } else if (fs::exists(input, error)) {
    paths.push_back(input);
  } else {
    problems->push_back(input + ": no such file or directory");
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// The words of a manifest line, each with its 0-based column; `#` starts a comment.
std::vector<std::pair<std::string, std::size_t>> manifest_words(std::string line) {
  const std::size_t comment = line.find('#');
  if (comment != std::string::npos) line.erase(comment);
  std::vector<std::pair<std::string, std::size_t>> words;
  for (std::size_t at = 0; at < line.size();) {
    at = line.find_first_not_of(" \t\r", at);
    if (at == std::string::npos) break;
    const std::size_t end = std::min(line.find_first_of(" \t\r", at), line.size());
    words.emplace_back(line.substr(at, end - at), at);
    at = end;
  }
  return words;
}

// The problem of an optimizer name (FitOptions::validate), or empty when it is known.
std::string optimizer_problem(const std::string& optimizer) {
  FitOptions options;
  options.optimizer = optimizer;
  for (const Problem& problem : options.validate()) {
    if (problem.field == "fit.optimizer") return problem.message;
  }
  return "";
}

// Sets one `key=value` option of a manifest line; the problem, or empty.
std::string set_manifest_option(const std::string& key, const std::string& value,
                                BatchCase* batch_case) {
  if (key == "name") {
    if (!is_safe_name(value)) {
      return "must be letters, digits, '-', '_' or '.' (not first), got \"" + value + "\"";
    }
    if (is_reserved_case_name(value)) return reserved_name_message(value);
    batch_case->name = value;
  } else if (key == "seed") {
    // What fit.random_seed and --seed take (fit/fit_spec.h seed_from_text).
    const std::optional<std::uint64_t> seed = seed_from_text(value);
    if (!seed) {
      return "must be a whole number from 0 to " + std::to_string(kMaxRandomSeed) + ", got \"" +
             value + "\"";
    }
    batch_case->random_seed = *seed;
  } else if (key == "monte_carlo") {
    const bool digits =
        value.find_first_not_of("0123456789") == std::string::npos && value.size() <= 19;
    const unsigned long long number = digits ? std::stoull(value) : 0;
    const auto most = static_cast<unsigned long long>(limits::kMaxMonteCarloSamples);
    if (!digits || number > most) {
      return "must be a whole number from 0 to " + std::to_string(most) + ", got \"" + value + "\"";
    }
    batch_case->monte_carlo = static_cast<int>(number);
  } else if (key == "optimizer") {
    const std::string problem = optimizer_problem(value);
    if (!problem.empty()) return problem;
    batch_case->optimizer = value;
  } else {
    return "unknown option (name, monte_carlo, optimizer, seed)";
  }
  return "";
}

// One manifest line's case; false (the problems added) when the line is bad.
bool read_manifest_line(
    const std::vector<std::pair<std::string, std::size_t>>& words, const fs::path& base,
    const std::function<void(std::size_t, const std::string&, const std::string&)>& problem,
    BatchCase* batch_case) {
  const fs::path path(words[0].first);
  batch_case->path = path.is_absolute() || base.empty() ? path.string() : (base / path).string();
  batch_case->name = path.stem().string();
  bool ok = true;
  std::map<std::string, std::size_t> seen;  // key, its 1-based column
  for (std::size_t w = 1; w < words.size(); ++w) {
    const auto& [word, column] = words[w];
    const std::size_t equals = word.find('=');
    const std::string key = word.substr(0, equals);
    const std::string value = equals == std::string::npos ? "" : word.substr(equals + 1);
    std::string message;
    if (equals == std::string::npos || value.empty()) {
      message = "expected key=value (name, monte_carlo, optimizer, seed)";
    } else if (const auto [at, first] = seen.emplace(key, column + 1); !first) {
      message = "given twice on this line (first at column " + std::to_string(at->second) + ")";
    } else {
      message = set_manifest_option(key, value, batch_case);
    }
    if (!message.empty()) {
      problem(column, key, message);
      ok = false;
    }
  }
  if (const std::string not_a_file = not_a_case_file(batch_case->path); !not_a_file.empty()) {
    problem(words[0].second, "case", batch_case->path + ": " + not_a_file);
    ok = false;
  } else if (seen.count("name") == 0 &&
             (!is_safe_name(batch_case->name) || is_reserved_case_name(batch_case->name))) {
    problem(words[0].second, "case",
            is_safe_name(batch_case->name)
                ? reserved_name_message(batch_case->name) + "; give it another name=NAME"
                : "its name is not usable as a file name in the output directory; give it a "
                  "name=NAME");
    ok = false;
  }
  return ok;
}

// The manifest's bytes; false (the problem added) when it is not a regular file of at most
// limits::kMaxManifestBytes (read_bounded_file).
bool read_manifest_bytes(const std::string& manifest, std::string* bytes,
                         std::vector<std::string>* problems) {
  const auto failure = [&](const std::string& message) {
    problems->push_back(manifest + ": " + message);
    return false;
  };
  const auto too_large = [&](std::uintmax_t size) {
    return failure("the manifest has " + grouped_digits(size) + " bytes, more than the " +
                   std::to_string(limits::kMaxManifestBytes >> 20) + " MiB (" +
                   grouped_digits(limits::kMaxManifestBytes) + " bytes) a manifest may have");
  };
  BoundedFile file = read_bounded_file(manifest, limits::kMaxManifestBytes);
  switch (file.problem) {
    case BoundedFile::Problem::None:
      break;
    case BoundedFile::Problem::CannotOpen:
      return failure("cannot open the manifest: " + file.detail);
    case BoundedFile::Problem::CannotRead:
      return failure("cannot read the manifest: " + file.detail);
    case BoundedFile::Problem::NotRegular:
      return failure("not a regular file (" + file.detail + "); a manifest is read from a file");
    case BoundedFile::Problem::TooLarge:
      return too_large(file.size);
  }
  *bytes = std::move(file.bytes);
  if (bytes->size() > limits::kMaxManifestBytes) return too_large(bytes->size());
  return true;
}

// The first byte of a line that is not valid UTF-8 or starts a control character (U+0000 to
// U+001F other than tab, DEL, U+0080 to U+009F; a CR only as the last byte, of a CR LF), and
// its problem; npos when there is none. An ESC would reach the terminal in the messages that
// quote a word of the line, and every path ends up in the results, which are UTF-8.
std::pair<std::size_t, std::string> manifest_text_problem(const std::string& line) {
  for (std::size_t at = 0; at < line.size();) {
    const auto byte = static_cast<unsigned char>(line[at]);
    const std::size_t length = utf8_sequence_length(line, at);
    if (length == 0) {
      return {at, "the manifest is not valid UTF-8 (byte 0" +
                      printable(line.substr(at, 1)).substr(1) + " here); save it as UTF-8"};
    }
    const bool c1 = byte == 0xC2 && static_cast<unsigned char>(line[at + 1]) <= 0x9F;
    const bool c0 =
        (byte < 0x20 && byte != '\t' && !(byte == '\r' && at + 1 == line.size())) || byte == 0x7F;
    if (c0 || c1) {
      char name[8];
      std::snprintf(name, sizeof name, "U+%04X",
                    c1 ? static_cast<unsigned char>(line[at + 1]) : static_cast<unsigned>(byte));
      return {at, std::string("the control character ") + name +
                      "; a manifest may hold no control characters (only tabs)"};
    }
    at += length;
  }
  return {std::string::npos, ""};
}

// The problems of a manifest, at most limits::kMaxProblems listed and the rest counted (a
// hostile manifest cannot make the list larger than itself).
class ManifestProblems {
 public:
  explicit ManifestProblems(std::vector<std::string>* problems) : problems_(problems) {}
  void add(std::string problem) {
    if (++count_ <= limits::kMaxProblems) {
      problems_->push_back(std::move(problem));
    } else if (first_unlisted_.empty()) {
      first_unlisted_ = problem.substr(0, problem.find(": ") + 2);  // its location
    }
  }
  void finish() {
    if (count_ <= limits::kMaxProblems) return;
    problems_->push_back(first_unlisted_ + "and " + std::to_string(count_ - limits::kMaxProblems) +
                         " more problems from here on, not listed (at most " +
                         std::to_string(limits::kMaxProblems) + " are)");
  }

 private:
  std::vector<std::string>* problems_;
  std::size_t count_ = 0;
  std::string first_unlisted_;  // the location of the first past the limit
};

// A manifest: one case a line, `PATH [name=NAME] [monte_carlo=N] [optimizer=NAME] [seed=N]`;
// a relative path is relative to the manifest's directory.
void read_manifest(const BatchCommandOptions& options, BatchCaseList* list) {
  const std::string& manifest = options.manifest_path;
  std::string text;
  if (!read_manifest_bytes(manifest, &text, &list->problems)) return;
  const fs::path base = fs::path(manifest).parent_path();
  ManifestProblems problems(&list->problems);
  std::size_t line_number = 0;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string where = manifest + ":" + std::to_string(++line_number) + ":";
    const std::size_t length = end - start;
    if (length > limits::kMaxManifestLineBytes) {
      problems.add(where + " the line has " + grouped_digits(length) + " bytes, more than the " +
                   std::to_string(limits::kMaxManifestLineBytes >> 10) + " KiB (" +
                   grouped_digits(limits::kMaxManifestLineBytes) +
                   " bytes) a manifest line may have");
      start = end + 1;
      continue;
    }
    const std::string line = text.substr(start, length);
    start = end + 1;
    if (const auto [at, message] = manifest_text_problem(line); at != std::string::npos) {
      problems.add(where + std::to_string(at + 1) + ": " + message);
      continue;
    }
    const auto words = manifest_words(line);
    if (words.empty()) continue;
    const auto problem = [&](std::size_t column, const std::string& field,
                             const std::string& message) {
      problems.add(where + std::to_string(column + 1) + ": " + field + ": " + message);
    };
    BatchCase batch_case;
    batch_case.monte_carlo = options.monte_carlo;
    batch_case.optimizer = options.optimizer;
    batch_case.random_seed = options.random_seed;
    if (read_manifest_line(words, base, problem, &batch_case)) list->cases.push_back(batch_case);
  }
  problems.finish();
}

void add_input_cases(const BatchCommandOptions& options, BatchCaseList* list) {
  for (const std::string& input : options.inputs) {
    for (const std::string& path : expand_input(input, &list->problems)) {
      BatchCase batch_case;
      batch_case.path = path;
      batch_case.name = fs::path(path).stem().string();
      batch_case.monte_carlo = options.monte_carlo;
      batch_case.optimizer = options.optimizer;
      batch_case.random_seed = options.random_seed;
      if (!is_safe_name(batch_case.name)) {
        list->problems.push_back(path +
                                 ": its name is not usable as a file name in the output "
                                 "directory; list it in a manifest with name=NAME");
      } else if (is_reserved_case_name(batch_case.name)) {
        list->problems.push_back(path + ": " + reserved_name_message(batch_case.name) +
                                 "; list it in a manifest with another name=NAME");
      } else {
        list->cases.push_back(batch_case);
      }
    }
  }
}

// Two cases whose files would meet: the same name, in any letter case (a file system may
// ignore it).
void same_name_problems(BatchCaseList* list) {
  std::map<std::string, const BatchCase*> by_name;
  for (const BatchCase& batch_case : list->cases) {
    std::string folded = batch_case.name;
    std::transform(folded.begin(), folded.end(), folded.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const auto [at, inserted] = by_name.emplace(folded, &batch_case);
    if (!inserted) {
      list->problems.push_back(batch_case.path + ": its results would be named \"" +
                               batch_case.name + "\" like those of " + at->second->path + " (\"" +
                               at->second->name +
                               "\"); give one of them another name=NAME in a manifest");
    }
  }
}

}  // namespace

bool is_glob_pattern(const std::string& input) {
  return input.find_first_of("*?[") != std::string::npos;
}

BatchCaseList list_batch_cases(const BatchCommandOptions& options) {
  BatchCaseList list;
  add_input_cases(options, &list);
  if (!options.manifest_path.empty()) read_manifest(options, &list);
  same_name_problems(&list);
  // A path from the command line or a directory is not checked like a manifest's text.
  for (std::string& problem : list.problems) problem = printable(problem);
  if (list.problems.empty() && list.cases.empty()) {
    list.problems.push_back(
        "smacfit batch: no cases; give directories, globs, case files or "
        "--manifest FILE");
  }
  return list;
}

}  // namespace smacfit

#include "tools/cli/batch_files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <system_error>

#include "tools/case/case_reader.h"
#include "tools/case/input_text.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/output_files.h"

namespace smacfit {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// A result larger than this is not read back (a hostile file could be of any size); the largest
// results, of a case with 10000 Monte Carlo samples, are tens of MB.
constexpr std::uintmax_t kMaxResultBytes = std::uintmax_t{1} << 30;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool file_exists(const fs::path& path) {
  std::error_code error;
  return fs::exists(path, error);
}

// A string member of an object, or empty when there is none of that type.
std::string string_member(const Json& object, const char* key) {
  if (!object.is_object()) return "";
  const auto at = object.find(key);
  return at != object.end() && at->is_string() ? at->get<std::string>() : std::string();
}

Json read_json(const fs::path& path) {
  std::error_code error;
  const std::uintmax_t size = fs::file_size(path, error);
  if (error || size > kMaxResultBytes) return Json(Json::value_t::discarded);
  return Json::parse(read_bytes(path), nullptr, false);
}

bool is_batch_summary(const fs::path& path) {
  return string_member(read_json(path), "format") == "smacfit-batch/1";
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// Why a file of a recorded hash cannot be trusted; empty when it can.
std::string recorded_file_problem(const fs::path& path, const std::string& sha256) {
  const std::string file = path.filename().string();
  if (sha256.empty()) return "its result records no hash of " + file;
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return file + " is missing";
  if (sha256_hex(read_bytes(path)) != sha256) return file + " is not as this batch wrote it";
  return "";
}

// A file a case names (its site.survey) that is one of the batch's outputs: read before any case
// runs, from each case's document, so that a case with other problems (which fails, while the
// summary is still written) is covered too.
void named_file_problems(const std::vector<BatchCase>& cases, const std::vector<fs::path>& outputs,
                         std::vector<std::string>* problems) {
  std::map<FileId, std::string> written;
  for (const fs::path& output : outputs) {
    if (const auto id = file_id(output.string())) written.emplace(*id, output.string());
  }
  if (written.empty()) return;
  for (const BatchCase& c : cases) {
    for (const CaseNamedFile& input : read_case_file(c.path).case_file.named_files) {
      const auto id = file_id(input.path);
      const auto output = id ? written.find(*id) : written.end();
      if (output == written.end()) continue;
      Diagnostic problem = input.where;
      problem.message = printable(input.path) + " is the batch's output " +
                        printable(output->second) +
                        " (the same file), which the batch would replace; an input is never "
                        "overwritten: choose an --out that holds no file a case reads";
      problems->push_back(problem.to_string());
    }
  }
}

void same_file_problems(const BatchCommandOptions& options, const std::vector<BatchCase>& cases,
                        const std::optional<FileId>& out_id, std::vector<std::string>* problems) {
  const fs::path out(options.output_dir);
  for (const std::string& input : options.inputs) {
    std::error_code error;
    if (!is_glob_pattern(input) && fs::is_directory(input, error) && file_id(input) == out_id) {
      problems->push_back("--out " + options.output_dir + ": is the input directory " + input +
                          ": the results (NAME.json) would be read as cases by the next run; "
                          "choose an --out outside it");
    }
  }
  std::map<FileId, std::string> inputs;
  if (!options.manifest_path.empty()) {
    if (const auto id = file_id(options.manifest_path)) inputs.emplace(*id, options.manifest_path);
  }
  for (const BatchCase& c : cases) {
    if (const auto id = file_id(c.path)) inputs.emplace(*id, c.path);
  }
  std::vector<fs::path> outputs;
  for (const BatchCase& c : cases) {
    const CaseFiles files = case_files(out, c.name);
    outputs.insert(outputs.end(), {files.json, files.report, files.html});
  }
  for (const std::string& name : summary_file_names()) outputs.push_back(out / name);
  for (const fs::path& output : outputs) {
    const auto id = file_id(output.string());
    const auto input = id ? inputs.find(*id) : inputs.end();
    if (input == inputs.end()) continue;
    problems->push_back(output.string() + ": is the input " + input->second +
                        " (the same file): the batch would replace it with a result; choose an "
                        "--out outside the case's folder, or give the case another name=NAME in "
                        "a manifest");
  }
  named_file_problems(cases, outputs, problems);
}

void foreign_file_problems(const fs::path& out, const std::vector<BatchCase>& cases,
                           std::vector<EarlierResult>* earlier,
                           std::vector<std::string>* problems) {
  const auto in_the_way = [&](const fs::path& path, const std::string& why) {
    problems->push_back(path.string() + ": is there and is not this batch's (" + why +
                        "); the batch replaces only files it wrote: move it away or choose "
                        "another --out");
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CaseFiles files = case_files(out, cases[i].name);
    (*earlier)[i] = read_earlier_result(files, cases[i].name);
    if ((*earlier)[i].claimed) continue;
    const std::string why =
        "no result of case \"" + cases[i].name + "\" in " + files.json.filename().string();
    for (const fs::path& path : {files.json, files.report, files.html}) {
      if (file_exists(path)) in_the_way(path, why);
    }
  }
  const bool summary_ours = is_batch_summary(out / "summary.json");
  for (const std::string& name : summary_file_names()) {
    if (file_exists(out / name) && !summary_ours) {
      in_the_way(out / name, "no summary.json of format smacfit-batch/1 beside it");
    }
  }
}

}  // namespace

CaseFiles case_files(const fs::path& output_dir, const std::string& name) {
  return {output_dir / (name + ".json"), output_dir / (name + ".md"),
          output_dir / (name + ".html")};
}

const std::vector<std::string>& summary_file_names() {
  static const std::vector<std::string> kNames = {"summary.csv", "summary.json", "index.html"};
  return kNames;
}

bool is_reserved_case_name(const std::string& name) {
  const std::string folded = lower(name);
  return folded == "summary" || folded == "index";
}

EarlierResult read_earlier_result(const CaseFiles& files, const std::string& name) {
  EarlierResult earlier;
  std::error_code error;
  if (!fs::is_regular_file(files.json, error)) return earlier;
  const Json result = read_json(files.json);
  const Json& batch = result.is_object() && result.contains("batch") ? result["batch"] : Json();
  if (string_member(batch, "name") != name) return earlier;
  earlier.claimed = true;
  earlier.input_sha256 = string_member(batch, "input_sha256");
  earlier.md_sha256 = string_member(batch, "md_sha256");
  earlier.html_sha256 = string_member(batch, "html_sha256");
  if (batch.contains("timeout_seconds") && batch["timeout_seconds"].is_number()) {
    earlier.timeout_seconds = batch["timeout_seconds"].get<double>();
  }
  earlier.fields = read_result_fields(result);
  return earlier;
}

std::string kept_result_problem(const CaseFiles& files, const EarlierResult& earlier) {
  if (!earlier.fields.entry) return earlier.fields.problem;
  std::string problem = recorded_file_problem(files.report, earlier.md_sha256);
  if (problem.empty()) problem = recorded_file_problem(files.html, earlier.html_sha256);
  return problem;
}

std::vector<std::string> remove_own_files(const CaseFiles& files, const std::string& name) {
  std::vector<std::string> notes;
  const EarlierResult earlier = read_earlier_result(files, name);
  const auto left = [&](const fs::path& path, const std::string& why) {
    if (file_exists(path)) notes.push_back(path.string() + ": left in place: " + why);
  };
  if (!earlier.claimed) {
    for (const fs::path& path : {files.json, files.report, files.html}) {
      left(path, "not a result of case \"" + name + "\" of this batch");
    }
    return notes;
  }
  std::error_code error;
  for (const auto& [path, sha256] :
       {std::pair{files.report, earlier.md_sha256}, std::pair{files.html, earlier.html_sha256}}) {
    if (recorded_file_problem(path, sha256).empty()) {
      fs::remove(path, error);
    } else {
      left(path, "not as this batch wrote it");
    }
  }
  fs::remove(files.json, error);
  return notes;
}

std::vector<std::string> output_directory_problems(const BatchCommandOptions& options,
                                                   const std::vector<BatchCase>& cases,
                                                   std::vector<EarlierResult>* earlier) {
  std::vector<std::string> problems;
  earlier->assign(cases.size(), EarlierResult{});
  const fs::path out(options.output_dir);
  std::error_code error;
  if (!fs::is_directory(out, error)) return problems;  // nothing in it; created later
  same_file_problems(options, cases, file_id(out.string()), &problems);
  if (problems.empty()) foreign_file_problems(out, cases, earlier, &problems);
  return problems;
}

OutputDirectoryLock::~OutputDirectoryLock() {
  if (fd_ >= 0) close(fd_);  // releases the lock
}

bool OutputDirectoryLock::lock(const fs::path& dir, std::string* problem) {
  fd_ = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) {
    *problem = dir.string() + ": cannot open the output directory: " +
               std::error_code(errno, std::generic_category()).message();
    return false;
  }
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    *problem = dir.string() +
               ": another smacfit batch is writing into this directory; wait for "
               "it to end or choose another --out";
    return false;
  }
  return true;
}

int sweep_temporaries(const fs::path& dir, const std::vector<BatchCase>& cases) {
  std::set<std::string> outputs(summary_file_names().begin(), summary_file_names().end());
  for (const BatchCase& c : cases) {
    for (const char* extension : {".json", ".md", ".html"}) outputs.insert(c.name + extension);
  }
  // `.FILE.smacfit-XXXXXX`: mkstemp's six letters and digits (tools/cli/output_files.cpp, which
  // shortens only a FILE longer than any of these: a case name has at most 200 bytes).
  const std::string marker = ".smacfit-";
  const std::size_t suffix = marker.size() + 6;
  int removed = 0;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string file = entry.path().filename().string();
    if (file.size() <= suffix + 1 || file.front() != '.') continue;
    const std::string tail = file.substr(file.size() - suffix);
    const bool random = std::all_of(tail.begin() + static_cast<long>(marker.size()), tail.end(),
                                    [](unsigned char c) { return std::isalnum(c) != 0; });
    if (tail.compare(0, marker.size(), marker) != 0 || !random) continue;
    if (outputs.count(file.substr(1, file.size() - 1 - suffix)) == 0) continue;
    std::error_code status_error;
    if (!entry.is_symlink(status_error) && entry.is_regular_file(status_error) &&
        fs::remove(entry.path(), status_error)) {
      ++removed;
    }
  }
  return removed;
}

}  // namespace smacfit

#include "tools/cli/cli_support.h"

#include <filesystem>

#include "core/limits.h"
#include "tools/case/case_document.h"
#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"
#include "tools/cli/output_files.h"

namespace smacfit {

bool report_case_problems(const CaseReadResult& read, const std::string& path, std::ostream& err) {
  if (read.ok()) return true;
  for (const Diagnostic& d : read.diagnostics) err << d.to_string() << '\n';
  const std::size_t count = read.problem_count();
  err << "smacfit: " << count << " problem" << (count == 1 ? "" : "s") << " in " << printable(path);
  if (read.unlisted_problems > 0) {
    err << " (the first " << read.diagnostics.size() - 1 << " listed)";
  }
  err << "; nothing was written\n";
  return false;
}

bool load_case(const std::string& path, CaseFile* case_file, std::ostream& err) {
  CaseReadResult read = read_case_file(path);
  if (!report_case_problems(read, path, err)) return false;
  *case_file = std::move(read.case_file);
  return true;
}

namespace {

// `site.survey: FILE` or `site.survey: {file: FILE, unit}` (tools/case/case_site.cpp).
std::vector<CaseNamedFile> named_files(const CaseDocument& document, const std::string& case_path) {
  std::vector<CaseNamedFile> files;
  for (const char* field : {"site.survey", "site.survey.file"}) {
    const DocumentNode node = document.find(field);
    if (!node.IsScalar() || node.Scalar().empty()) continue;
    std::filesystem::path path(node.Scalar());
    if (path.is_relative()) path = std::filesystem::path(case_path).parent_path() / path;
    CaseNamedFile file;
    file.path = path.string();
    file.where.file = case_path;
    file.where.line = node.Mark().line + 1;
    file.where.column = node.Mark().column + 1;
    file.where.field = field;
    files.push_back(std::move(file));
  }
  return files;
}

}  // namespace

std::vector<CaseNamedFile> case_named_files(const CaseFile& case_file) {
  if (!case_file.document) return {};
  return named_files(*case_file.document, case_file.path);
}

std::vector<CaseNamedFile> case_named_files_at(const std::string& path) {
  const BoundedFile file = read_bounded_file(path, limits::kMaxCaseBytes);
  if (file.problem != BoundedFile::Problem::None || file.bytes.size() > limits::kMaxCaseBytes ||
      !utf8_problems(file.bytes, path).empty()) {
    return {};
  }
  const std::shared_ptr<const CaseDocument> document =
      read_document(file.bytes, [](const DocumentProblem&) {});
  if (!document) return {};
  return named_files(*document, path);
}

bool case_files_are_safe(const CaseFile& case_file, const std::vector<NamedPath>& outputs,
                         std::ostream& err) {
  bool safe = true;
  for (const CaseNamedFile& input : case_named_files(case_file)) {
    for (const NamedPath& output : outputs) {
      if (output.path.empty() || !output_would_replace(output.path, input.path)) continue;
      Diagnostic problem = input.where;
      problem.message = output.option + " " + printable(output.path) + " would overwrite " +
                        printable(input.path) +
                        ", the file this field names, which the command reads; an input is never "
                        "overwritten";
      err << problem.to_string() << '\n';
      safe = false;
    }
  }
  if (!safe) err << "smacfit: nothing was run or written\n";
  return safe;
}

}  // namespace smacfit

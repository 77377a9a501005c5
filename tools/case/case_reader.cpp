#include "tools/case/case_reader.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "core/structure.h"
#include "tools/case/case_document.h"
#include "tools/case/case_fields.h"
#include "tools/case/case_parser.h"
#include "tools/case/case_site.h"
#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"
#include "tools/case/unit_hints.h"

namespace smacfit {

std::string sha256_hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int digest_length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &digest_length, EVP_sha256(), nullptr) != 1) {
    return "";
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < digest_length; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 0x0F]);
  }
  return hex;
}

std::string Diagnostic::to_string() const {
  std::string text = printable(file);  // a file name is not checked like the text of a case
  if (line > 0) {
    text += ":" + std::to_string(line);
    if (column > 0) text += ":" + std::to_string(column);
  }
  text += ": ";
  if (!field.empty()) text += field + ": ";
  return text + message;
}

namespace case_reading {

namespace {

constexpr std::string_view kFormat = "smacfit/1";

}  // namespace

void CaseParser::read_root(const Field& root) {
  if (!root.node.IsMap()) {
    reporter_.error(root.mark, "",
                    "a case file must be a map with format, name, vehicles and start; got " +
                        node_kind(root.node));
    return;
  }
  MapFields map(reporter_, root);
  if (const auto format = map.required("format")) {
    if (const auto text = read_text(*format); text && *text != kFormat) {
      error(*format, "must be \"" + std::string(kFormat) + "\", got \"" + *text + "\"");
    }
  }
  if (const auto name = map.required("name")) scenario_.name = read_text(*name).value_or("");
  if (const auto notes = map.optional("notes")) scenario_.notes = read_text(*notes).value_or("");
  if (const auto units = map.optional("units")) {  // the text outputs' system (smacfit)
    if (const auto text = read_text(*units); text && !unit_system_named(*text)) {
      error(*units, "must be \"si\" or \"us\", got \"" + *text + "\"");
    }
  }
  if (const auto surface = map.optional("surface")) read_surface(*surface);
  if (const auto vehicles = map.required("vehicles")) read_vehicles(*vehicles);
  scenario_.start.assign(scenario_.vehicles.size(), StartState{});
  if (const auto start = map.required("start")) read_start(*start);
  if (const auto simulation = map.optional("simulation")) read_simulation(*simulation);
  if (const auto constraints = map.optional("constraints")) read_constraints(*constraints);
  if (const auto evidence = map.optional("evidence")) read_evidence(*evidence);
  if (const auto fit = map.optional("fit")) read_fit(*fit);
  if (const auto site = map.optional("site")) read_site(*site);  // the diagram's road (smacfit)
  map.finish();
}

namespace {

// `path` with its longest enclosing path (itself, or the part before a '.' or a '[') that
// `replacements` has replaced by its replacement; unchanged when none has one.
std::string replaced_prefix(const std::string& path,
                            const std::map<std::string, std::string>& replacements) {
  if (replacements.empty()) return path;
  for (std::size_t at = path.size(); at > 0; --at) {
    if (at < path.size() && path[at] != '.' && path[at] != '[') continue;
    const auto found = replacements.find(path.substr(0, at));
    if (found != replacements.end()) return found->second + path.substr(at);
  }
  return path;
}

}  // namespace

void CaseParser::alias(const std::string& model_path, const std::string& file_path) {
  if (model_path != file_path) aliases_[model_path] = file_path;
}

void CaseParser::reorder(const std::string& model_path, const std::string& file_path) {
  if (model_path != file_path) reordered_[model_path] = file_path;
}

std::string CaseParser::file_path(const std::string& model_path) const {
  return replaced_prefix(replaced_prefix(model_path, reordered_), aliases_);
}

// The ranges of the model's values are decided by the structs' validate() (core/rules.cpp,
// rules_vehicle.cpp, rules_evidence.cpp), once, whether or not the file has problems of the
// reader's own, so that every problem is listed at once. Each problem is located at the field of
// the file its path leads to (a wheel's value read from `front`: there), and told once; not at all
// where the reader has already told it. Past the listing limit the reader's problems are not all
// remembered, and the rules would only add to a count: they are not applied.
void CaseParser::add_rule_problems() {
  if (reporter_.count() >= limits::kMaxProblems) return;
  std::vector<Problem> problems = scenario_.validate(RuleSet::Case);
  // The fit block's own (fit/fit_spec.cpp); the rest of what a fit needs is the fit command's.
  for (Problem& problem : fit_.validate()) problems.push_back(std::move(problem));
  std::set<std::pair<std::string, std::string>> told;
  for (Problem& problem : problems) {
    problem.field = file_path(problem.field);
    if (reporter_.settled(problem.field)) continue;
    if (!told.emplace(problem.field, problem.message).second) continue;
    reporter_.add(rule_diagnostic(case_file_, std::move(problem)));
  }
}

}  // namespace case_reading

using case_reading::CaseParser;
using case_reading::Field;
using case_reading::mark_of;
using case_reading::Reporter;

namespace {

std::string too_large_message(std::uintmax_t size) {
  return "the file has " + grouped_digits(size) + " bytes, more than the " +
         std::to_string(limits::kMaxCaseBytes >> 20) + " MiB (" +
         grouped_digits(limits::kMaxCaseBytes) + " bytes) a case may have";
}

}  // namespace

Diagnostic CaseFile::diagnostic(const std::string& field, std::string message) const {
  Diagnostic diagnostic;
  diagnostic.file = path;
  diagnostic.field = field;
  diagnostic.message = std::move(message);
  // The field, or the deepest part of its path the file has (a missing key: its map).
  const DocumentMark mark = document ? document->locate(field) : DocumentMark{};
  diagnostic.line = mark.is_null() ? 1 : mark.line + 1;
  diagnostic.column = mark.is_null() ? 1 : mark.column + 1;
  // A bare number among values in one unit that fails a range: "did you mean 12 in?". Here,
  // where every problem after reading becomes its text (the reader's own: read_case_text).
  if (units_written) {
    diagnostic.message += units_written->hint(field, written_at(field), diagnostic.message);
  }
  return diagnostic;
}

std::string CaseFile::written_at(const std::string& field) const {
  if (!document) return "";
  const DocumentNode node = document->find(field);
  return node.IsScalar() ? node.Scalar() : "";
}

std::vector<Diagnostic> CaseFile::warnings() const {
  std::vector<Diagnostic> located;
  if (!units_written) return located;
  const auto written = [this](const std::string& field) { return written_at(field); };
  for (auto& [field, message] : units_written->warnings(limits::kMaxProblems, written)) {
    located.push_back(diagnostic(field, std::move(message)));
  }
  std::stable_sort(located.begin(), located.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::pair(a.line, a.column) < std::pair(b.line, b.column);
  });
  return located;
}

std::vector<Diagnostic> CaseFile::diagnostics(const std::vector<Problem>& problems) const {
  std::vector<Diagnostic> located;
  located.reserve(problems.size());
  for (const Problem& problem : problems)
    located.push_back(diagnostic(problem.field, problem.message));
  return located;
}

CaseReadResult read_case_text(const std::string& text, const std::string& file_label) {
  CaseReadResult result;
  result.case_file.path = file_label;
  result.case_file.sha256 = sha256_hex(text);
  result.case_file.text = text;
  const DocumentMark start_mark{0, 0};  // the start of the document
  Reporter reporter(file_label);
  if (text.size() > limits::kMaxCaseBytes) {
    reporter.error(start_mark, "", too_large_message(text.size()));
    result.diagnostics = reporter.take();
    return result;
  }
  // Not UTF-8: nothing further is read (the parser's messages would quote the bad bytes).
  result.diagnostics = utf8_problems(text, file_label);
  if (!result.diagnostics.empty()) return result;
  for (Diagnostic& comma : trailing_comma_problems(text, file_label)) {
    reporter.error(DocumentMark{comma.line - 1, comma.column - 1}, "", comma.message);
  }
  const std::size_t before = reporter.count();
  const std::shared_ptr<const CaseDocument> document =
      read_document(text, [&reporter](DocumentProblem problem) {
        reporter.error(problem.mark, problem.field, problem.message);
      });
  // A document with tags, repeated collections, merge keys or control characters is not read
  // further: its values are not what they seem, or could not be shown.
  if (document) result.case_file.named_files = files_named_in(*document, file_label);
  if (document && reporter.count() == before) {
    result.case_file.document = document;
    const DocumentNode root = document->root();
    if (root.IsNull()) {
      reporter.error(start_mark, "",
                     "the case is empty; expected a map with format, name, vehicles and start");
    } else {
      result.case_file.has_fit_section = root.IsMap() && root.find("fit").IsDefined();
      if (root.IsMap()) result.case_file.units = unit_system_named(root.find("units").Scalar());
      auto units_written = std::make_shared<UnitLog>();
      CaseParser parser(reporter, result.case_file, *units_written);
      parser.read_root(Field{root, "", mark_of(root, start_mark)});
      // The stiffness matched once, from the evidence as read (core/structure.h).
      resolve_matching_depths(&result.case_file.scenario);
      // The reader's problems get their unit hints once every quantity is known (a block's
      // later values too); those made after this, in CaseFile::diagnostic.
      reporter.amend([&](Diagnostic& d) {
        if (d.file == file_label) {
          d.message +=
              units_written->hint(d.field, result.case_file.written_at(d.field), d.message);
        }
      });
      result.case_file.units_written = units_written;
      parser.add_rule_problems();
    }
  }
  result.unlisted_problems = reporter.unlisted();
  result.diagnostics = reporter.take();
  return result;
}

CaseReadResult read_case_file(const std::string& path) {
  const auto failure = [&path](std::string message) {
    CaseReadResult result;
    result.case_file.path = path;
    Diagnostic diagnostic;
    diagnostic.file = path;
    diagnostic.message = std::move(message);
    result.diagnostics.push_back(std::move(diagnostic));
    return result;
  };
  const BoundedFile file = read_bounded_file(path, limits::kMaxCaseBytes);
  switch (file.problem) {
    case BoundedFile::Problem::None:
      break;
    case BoundedFile::Problem::CannotOpen:
      return failure("cannot open the case file: " + file.detail);
    case BoundedFile::Problem::CannotRead:
      return failure("cannot read the case file: " + file.detail);
    case BoundedFile::Problem::NotRegular:
      return failure("not a regular file (" + file.detail + "); a case is read from a file");
    case BoundedFile::Problem::TooLarge:
      return failure(too_large_message(file.size));
  }
  return read_case_text(file.bytes, path);
}

}  // namespace smacfit

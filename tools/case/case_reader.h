// Reads a case file (YAML, or JSON of the same structure) into a Scenario and a FitSpec,
// implementing cases/case-format.md. Every problem is collected and reported with
// file, line, column and field path; nothing is printed here.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/problem.h"
#include "core/scenario.h"
#include "core/units.h"
#include "fit/fit_spec.h"
#include "tools/case/site_geometry.h"

namespace smacfit {

// One problem found in a case file.
struct Diagnostic {
  std::string file;
  int line = 0;         // 1-based; 0 when unknown
  int column = 0;       // 1-based; 0 when unknown
  std::string field;    // path such as "vehicles[0].mass"
  std::string message;  // what is wrong, e.g. "must be > 0 kg, got -5"

  // "case.yaml:14:9: vehicles[0].mass: must be > 0 kg, got -5"
  std::string to_string() const;
};

// A file a case names besides itself (cases/case-format.md: its `site.survey`), resolved as the
// reader reads it (a relative path from the case file's folder), with where the case names it
// (`where`: the case file, line, column and field; no message).
struct CaseNamedFile {
  std::string path;
  Diagnostic where;
};

class CaseDocument;  // tools/case/case_document.h
class UnitLog;       // tools/case/unit_hints.h

struct CaseFile {
  std::string path;
  std::string sha256;  // of the file's bytes, hex
  std::string text;    // the file's bytes
  Scenario scenario;
  FitSpec fit;
  // The road geometry of the diagram (`site`), drawn and never simulated.
  SiteGeometry site;
  bool has_fit_section = false;  // the case has a `fit` section: it is meant to be fitted
  // The top-level `units` (the text outputs' system); unset: tools/case/unit_system.h guesses.
  std::optional<UnitSystem> units;
  // The file's values and where each is, so that problems found after reading
  // (tools/case/case_rules.h) are located like the reader's own.
  std::shared_ptr<const CaseDocument> document;
  // Every quantity as the file writes it, for the hints on a number written without a unit
  // among values that carry one (tools/case/unit_hints.h).
  std::shared_ptr<const UnitLog> units_written;
  // The files the case names, found in its document, so also when the case has other problems
  // (what no output may replace: tools/cli/cli_support.h).
  std::vector<CaseNamedFile> named_files;

  // A problem at `field`, located at the field, or at the deepest part of its path the file
  // has (a missing key: at its map); at the start of the file when none is.
  Diagnostic diagnostic(const std::string& field, std::string message) const;
  // Each problem located at the field its path names (the edge where the text is made).
  std::vector<Diagnostic> diagnostics(const std::vector<Problem>& problems) const;
  // What `check` warns of: each number written without a unit among values in one unit
  // ("written without a unit among values in in: read as 1 m; did you mean 1 in?").
  std::vector<Diagnostic> warnings() const;
  // The text of the scalar at `field` as the file writes it ("" when there is none).
  std::string written_at(const std::string& field) const;
};

struct CaseReadResult {
  CaseFile case_file;  // meaningful only when ok(), but for its path and named_files
  // The problems found: at most limits::kMaxProblems, then (when there are more) one that
  // counts the others, which are not listed.
  std::vector<Diagnostic> diagnostics;
  std::size_t unlisted_problems = 0;  // counted by that last diagnostic
  bool ok() const { return diagnostics.empty(); }
  // Every problem found, listed or not.
  std::size_t problem_count() const {
    return unlisted_problems == 0 ? diagnostics.size() : diagnostics.size() - 1 + unlisted_problems;
  }
};

// The SHA-256 of `bytes`, in hex.
std::string sha256_hex(const std::string& bytes);

// Reads and validates the file at `path`.
CaseReadResult read_case_file(const std::string& path);

// Reads and validates case text; `file_label` names it in diagnostics.
CaseReadResult read_case_text(const std::string& text, const std::string& file_label);

}  // namespace smacfit

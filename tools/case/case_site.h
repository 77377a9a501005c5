// The reading of a case's road geometry (tools/case/site_geometry.h) from a total station's
// survey: a CSV of x, y, code (cases/case-format.md, "site"), and the bounds of a site.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tools/case/case_reader.h"
#include "tools/case/site_geometry.h"

namespace smacfit {

// The bounds of a site (cases/case-format.md, "Limits"): enough for any scene survey, small
// enough that the diagram stays a drawing.
inline constexpr std::size_t kMaxSiteFeatures = 1000;        // lines and polygons, each
inline constexpr std::size_t kMaxSitePoints = 100000;        // all lines and polygons together
inline constexpr std::size_t kMaxSiteFeaturePoints = 10000;  // of one line or polygon
inline constexpr std::size_t kMaxSurveyCodeBytes = 64;

// The features of a survey's text: points sharing a code joined in file order, a code whose
// last point repeats its first closed into a polygon (the repeat dropped). A bare number is in
// `metres_per_number` metres; a cell may also be a length with its unit ("12.5 ft"). Each
// problem is located in `file_label` with `field` as its path ("site.survey.x").
struct SurveyRead {
  std::vector<SiteFeature> lines;
  std::vector<SiteFeature> polygons;
  std::size_t points = 0;
  std::vector<Diagnostic> problems;
};
// A file the case at `case_path` names (`survey: FILE`): a relative path from its folder.
std::string path_named_by_case(const std::string& case_path, const std::string& named);

// The files a case's document names (`site.survey`, `site.survey.file`), each located where it is
// named; read from the document alone, so also when the case has other problems.
std::vector<CaseNamedFile> files_named_in(const CaseDocument& document,
                                          const std::string& case_path);

SurveyRead read_survey_text(const std::string& text, const std::string& file_label,
                            const std::string& field, double metres_per_number,
                            std::size_t max_points = kMaxSitePoints);

}  // namespace smacfit

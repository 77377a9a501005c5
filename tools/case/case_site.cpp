// The `site` block of a case (cases/case-format.md, "site"): lines and polygons written in the
// case, and the survey CSV a total station exports, read at a bounded cost.
#include "tools/case/case_site.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/limits.h"
#include "tools/case/case_fields.h"
#include "tools/case/case_parser.h"
#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"

namespace smacfit {

namespace {

using case_reading::is_yaml_non_finite;
using case_reading::plain_number;

std::string_view trimmed(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

std::string lowercase(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

// One cell of a row: its text (trimmed) and its 1-based column.
struct Cell {
  std::string_view text;
  int column = 1;
};

std::vector<Cell> split_row(std::string_view row) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = row.find(',', start);
    const std::string_view raw =
        row.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const std::string_view text = trimmed(raw);
    const std::size_t lead = text.empty() ? 0 : static_cast<std::size_t>(text.data() - raw.data());
    cells.push_back({text, static_cast<int>(start + lead + 1)});
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

// A length cell in metres: a bare number in the survey's unit, or "<number> <unit>".
std::optional<double> survey_length(std::string_view cell, double metres_per_number,
                                    std::string* problem) {
  const std::string text(cell);
  std::optional<double> metres;
  if (text.empty()) {
    *problem = "expected a number or a length such as \"12.5 ft\", got an empty field";
    return std::nullopt;
  }
  if (const std::optional<double> number = plain_number(text)) {
    if (std::isfinite(*number)) metres = *number * metres_per_number;
  } else if (!is_yaml_non_finite(text)) {
    const QuantityResult parsed = parse_quantity(text, Dimension::Length);
    if (!parsed.value_si) {
      const bool numeric_start = text.find_first_of("0123456789") == 0 ||
                                 ((text[0] == '-' || text[0] == '+' || text[0] == '.') &&
                                  text.find_first_of("0123456789") == 1);
      // The parser's message quotes the cell, which no check of the case's text has seen.
      *problem = numeric_start ? printable(parsed.problem ? parsed.problem->message : "")
                               : "expected a number or a length such as \"12.5 ft\", got '" +
                                     printable(text) + "'";
      return std::nullopt;
    }
    metres = parsed.value_si;
  }
  if (!metres || !std::isfinite(*metres)) {
    *problem = "must be a finite number, got " + printable(text);
    return std::nullopt;
  }
  if (std::abs(*metres) > quantity_limit(Dimension::Length)) {
    *problem =
        "out of range: a length may be at most 100000 m in magnitude, got " + printable(text);
    return std::nullopt;
  }
  return metres;
}

// A code as a name of the diagram: short, UTF-8, no control character.
std::string code_problem(std::string_view code) {
  if (code.empty()) return "expected a code naming the line the point belongs to, got nothing";
  if (code.size() > kMaxSurveyCodeBytes) {
    return "at most " + std::to_string(kMaxSurveyCodeBytes) + " bytes, got " +
           std::to_string(code.size());
  }
  const std::string text(code);
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) return "is not UTF-8 text";
    const auto c = static_cast<unsigned char>(text[i]);
    const bool c1 = length == 2 && c == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0;
    if (c < 0x20 || c == 0x7F || c1) return "contains a control character";
    i += length;
  }
  return "";
}

// Reads the rows of a survey into its features (in the order their codes first appear).
class SurveyParser {
 public:
  SurveyParser(const std::string& label, const std::string& field, double metres_per_number,
               std::size_t max_points)
      : label_(label),
        field_(field),
        metres_per_number_(metres_per_number),
        max_points_(max_points) {}

  SurveyRead read(const std::string& text);

 private:
  struct Pending {
    SiteFeature feature;
    int first_line = 0;
    bool too_long = false;
  };

  void problem(int line, int column, const std::string& sub_field, std::string message) {
    Diagnostic d;
    d.file = label_;
    d.line = line;
    d.column = column;
    d.field = sub_field.empty() ? field_ : field_ + "." + sub_field;
    d.message = std::move(message);
    read_.problems.push_back(std::move(d));
  }
  bool stopped() const { return stopped_; }
  void read_row(std::string_view row, int line);
  void add_point(std::string_view code, const Vec2& point, int line, int column);
  void close_features();

  std::string label_;
  std::string field_;
  double metres_per_number_;
  std::size_t max_points_;
  SurveyRead read_;
  std::vector<Pending> pending_;
  std::unordered_map<std::string, std::size_t> by_code_;
  std::unordered_set<std::string> incomplete_;  // codes of a row that could not be read
  bool header_allowed_ = true;
  bool stopped_ = false;
};

SurveyRead SurveyParser::read(const std::string& text) {
  int line = 0;
  for (std::size_t start = 0; start < text.size() && !stopped();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    std::string_view row(text.data() + start, end - start);
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    start = end + 1;
    const std::string_view content = trimmed(row);
    if (content.empty() || content.front() == '#') continue;
    read_row(row, line);
    if (read_.problems.size() >= limits::kMaxProblems) {
      problem(line, 1, "",
              "more than " + std::to_string(limits::kMaxProblems) +
                  " problems; the survey was read no further");
      stopped_ = true;
    }
  }
  if (!stopped()) close_features();
  return std::move(read_);
}

void SurveyParser::read_row(std::string_view row, int line) {
  const std::vector<Cell> cells = split_row(row);
  const bool header = header_allowed_ && cells.size() == 3 && lowercase(cells[0].text) == "x" &&
                      lowercase(cells[1].text) == "y" && lowercase(cells[2].text) == "code";
  header_allowed_ = false;
  if (header) return;
  if (cells.size() != 3) {
    const int column = cells.size() > 3 ? cells[3].column : 1;
    problem(line, column, "",
            "each row must have 3 fields x, y, code (comma-separated), got " +
                std::to_string(cells.size()));
    return;
  }
  std::string x_problem, y_problem;
  const std::optional<double> x = survey_length(cells[0].text, metres_per_number_, &x_problem);
  const std::optional<double> y = survey_length(cells[1].text, metres_per_number_, &y_problem);
  const std::string code_issue = code_problem(cells[2].text);
  if (!x) problem(line, cells[0].column, "x", x_problem);
  if (!y) problem(line, cells[1].column, "y", y_problem);
  if (!code_issue.empty()) problem(line, cells[2].column, "code", code_issue);
  if (!code_issue.empty()) return;
  if (x && y) {
    add_point(cells[2].text, Vec2(*x, *y), line, cells[0].column);
  } else {
    incomplete_.emplace(cells[2].text);  // its count of points is not known: not checked
  }
}

void SurveyParser::add_point(std::string_view code, const Vec2& point, int line, int column) {
  if (read_.points >= max_points_) {
    problem(line, column, "",
            "more than " + grouped_digits(max_points_) + " points; a site may have at most " +
                grouped_digits(kMaxSitePoints) + " points in all");
    stopped_ = true;
    return;
  }
  auto [it, added] = by_code_.try_emplace(std::string(code), pending_.size());
  if (added) {
    if (pending_.size() >= kMaxSiteFeatures) {
      problem(line, column, "code",
              "more than " + std::to_string(kMaxSiteFeatures) +
                  " codes; a survey may have at most that many lines and polygons");
      stopped_ = true;
      return;
    }
    pending_.push_back({SiteFeature{"", std::string(code), {}}, line, false});
  }
  Pending& feature = pending_[it->second];
  if (feature.feature.points.size() >= kMaxSiteFeaturePoints) {
    if (!feature.too_long) {
      problem(line, column, "",
              "code '" + feature.feature.code + "' has more than " +
                  grouped_digits(kMaxSiteFeaturePoints) +
                  " points; a line may have at most that many");
    }
    feature.too_long = true;
    return;
  }
  feature.feature.points.push_back(point);
  ++read_.points;
}

// Each code's points become a line, or a polygon when the last repeats the first.
void SurveyParser::close_features() {
  for (Pending& pending : pending_) {
    std::vector<Vec2>& points = pending.feature.points;
    const std::string& code = pending.feature.code;
    if (pending.too_long || incomplete_.contains(code)) continue;
    if (points.size() < 2) {
      problem(pending.first_line, 1, "",
              "code '" + code +
                  "' has one point; a line needs at least 2 (or repeat the first "
                  "point at the end to close a polygon)");
      continue;
    }
    if (points.front() == points.back()) {
      if (points.size() < 4) {
        problem(pending.first_line, 1, "",
                "code '" + code + "' closes after " + std::to_string(points.size() - 1) +
                    " points; a polygon needs at least 3");
        continue;
      }
      points.pop_back();
      read_.polygons.push_back(std::move(pending.feature));
    } else {
      read_.lines.push_back(std::move(pending.feature));
    }
  }
}

}  // namespace

std::string path_named_by_case(const std::string& case_path, const std::string& named) {
  std::filesystem::path path(named);
  if (path.is_relative()) path = std::filesystem::path(case_path).parent_path() / path;
  return path.string();
}

std::vector<CaseNamedFile> files_named_in(const CaseDocument& document,
                                          const std::string& case_path) {
  std::vector<CaseNamedFile> files;
  for (const char* field : {"site.survey", "site.survey.file"}) {
    const DocumentNode node = document.find(field);
    if (!node.IsScalar() || node.Scalar().empty()) continue;
    CaseNamedFile file;
    file.path = path_named_by_case(case_path, node.Scalar());
    file.where.file = case_path;
    file.where.line = node.Mark().line + 1;
    file.where.column = node.Mark().column + 1;
    file.where.field = field;
    files.push_back(std::move(file));
  }
  return files;
}

SurveyRead read_survey_text(const std::string& text, const std::string& file_label,
                            const std::string& field, double metres_per_number,
                            std::size_t max_points) {
  SurveyParser parser(file_label, field, metres_per_number, max_points);
  return parser.read(text);
}

namespace case_reading {

void CaseParser::read_site(const Field& field) {
  if (!expect_map(field, "a map {lines, polygons, survey}")) return;
  MapFields map(reporter_, field);
  const auto lines = map.optional("lines");
  const auto polygons = map.optional("polygons");
  const auto survey = map.optional("survey");
  if (lines) read_site_features(*lines, false);
  if (polygons) read_site_features(*polygons, true);
  if (survey) read_survey(*survey);
  map.finish();
  if (!lines && !polygons && !survey) error(field, "needs lines, polygons or a survey");
}

// `lines` or `polygons`: each a list of points, or {name, points}.
void CaseParser::read_site_features(const Field& field, bool polygons) {
  if (!expect_sequence(field, polygons ? "a list of polygons" : "a list of lines")) return;
  if (!within_count(field, kMaxSiteFeatures, polygons ? "polygons" : "lines")) return;
  const std::size_t needed = polygons ? 3 : 2;
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const Field item = element(field, i);
    SiteFeature feature;
    std::optional<Field> points = item;
    std::optional<MapFields> map;
    if (item.node.IsMap()) {
      map.emplace(reporter_, item);
      if (const auto name = map->optional("name")) feature.name = read_text(*name).value_or("");
      points = map->required("points");
    }
    if (points) {
      feature.points = read_points(*points, kMaxSiteFeaturePoints);
      const std::size_t written = points->node.IsSequence() ? points->node.size() : 0;
      if (points->node.IsSequence() && written < needed) {
        error(*points, std::string(polygons ? "a polygon" : "a line") + " needs at least " +
                           std::to_string(needed) + " points, got " + std::to_string(written));
      }
    }
    if (map) map->finish();
    (polygons ? site_.polygons : site_.lines).push_back(std::move(feature));
  }
  if (site_.point_count() > kMaxSitePoints) {
    error(field, "the site has more than " + grouped_digits(kMaxSitePoints) +
                     " points in all, which is more than a site may have");
  }
}

// `survey: FILE` or `survey: {file, unit}`: the CSV resolved against the case's directory.
void CaseParser::read_survey(const Field& field) {
  std::optional<Field> file_field = field;
  double metres_per_number = 1.0;
  if (field.node.IsMap()) {
    MapFields map(reporter_, field);
    file_field = map.required("file");
    if (const auto unit = map.optional("unit")) {
      if (const auto text = read_text(*unit)) {
        if (const auto factor = unit_factor(Dimension::Length, *text)) {
          metres_per_number = *factor;
        } else {
          std::string units;
          for (const std::string_view name : accepted_units(Dimension::Length)) {
            units += (units.empty() ? "" : ", ") + std::string(name);
          }
          error(*unit, "must be a length unit (" + units + "), got '" + *text + "'");
        }
      }
    }
    map.finish();
  }
  if (!file_field) return;
  if (!file_field->node.IsScalar()) {
    error(*file_field, "expected the survey's file name (a CSV of x, y, code), got " +
                           node_kind(file_field->node));
    return;
  }
  const std::string file = file_field->node.Scalar();
  const std::string path = path_named_by_case(case_file_.path, file);
  const BoundedFile read = read_bounded_file(path, limits::kMaxCaseBytes);
  const std::string shown = "'" + printable(path) + "'";
  switch (read.problem) {
    case BoundedFile::Problem::None:
      break;
    case BoundedFile::Problem::CannotOpen:
      return error(*file_field, "cannot open the survey " + shown + ": " + read.detail);
    case BoundedFile::Problem::CannotRead:
      return error(*file_field, "cannot read the survey " + shown + ": " + read.detail);
    case BoundedFile::Problem::NotRegular:
      return error(*file_field,
                   "the survey " + shown + " is not a regular file (" + read.detail + ")");
    case BoundedFile::Problem::TooLarge:
      return error(*file_field, "the survey " + shown + " has " + grouped_digits(read.size) +
                                    " bytes, more than the " +
                                    std::to_string(limits::kMaxCaseBytes >> 20) +
                                    " MiB a survey may have");
  }
  if (read.bytes.size() > limits::kMaxCaseBytes) {  // grown since it was opened
    return error(*file_field, "the survey " + shown + " is larger than the " +
                                  std::to_string(limits::kMaxCaseBytes >> 20) +
                                  " MiB a survey may have");
  }
  const std::size_t room = kMaxSitePoints - std::min(kMaxSitePoints, site_.point_count());
  SurveyRead survey = read_survey_text(read.bytes, path, field.path, metres_per_number, room);
  for (Diagnostic& problem : survey.problems) reporter_.add(std::move(problem));
  for (SiteFeature& line : survey.lines) site_.lines.push_back(std::move(line));
  for (SiteFeature& polygon : survey.polygons) site_.polygons.push_back(std::move(polygon));
  site_.survey = SiteSurvey{file, path, sha256_hex(read.bytes), survey.points};
}

}  // namespace case_reading

}  // namespace smacfit

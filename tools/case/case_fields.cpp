#include "tools/case/case_fields.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <system_error>
#include <tuple>

#include "core/limits.h"
#include "fit/fit_spec.h"
#include "tools/case/case_parser.h"
#include "tools/case/input_text.h"
#include "tools/case/unit_hints.h"

namespace smacfit::case_reading {

// The document keeps limits::kMaxListLength items of a list: every list the reader reads has
// a limit no larger, checked before its items are read.
static_assert(limits::kMaxListLength >= limits::kMaxPoints &&
              limits::kMaxListLength >= limits::kMaxTableRows &&
              limits::kMaxListLength >= limits::kMaxListEntries &&
              limits::kMaxListLength >= limits::kMaxPolygonPoints);

std::string join_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// An SI value as the user reads it: angles in deg, with the unit named.
std::string si_text(double value_si, Dimension dimension) {
  const std::string_view unit = display_unit(dimension);
  std::string text = number_text(si_to_display(dimension, value_si));
  if (!unit.empty()) text += " " + std::string(unit);
  return text;
}

std::string node_kind(const DocumentNode& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  return "an empty value";
}

std::string comma_list(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

bool is_extension_key(std::string_view key) { return key.starts_with("x-"); }

// A plain number in the YAML sense: the whole scalar is a decimal number (leading '+' allowed).
std::optional<double> plain_number(const std::string& text) {
  std::string_view view = text;
  while (!view.empty() && view.front() == ' ') view.remove_prefix(1);
  while (!view.empty() && view.back() == ' ') view.remove_suffix(1);
  const bool explicit_plus = view.starts_with('+');
  if (explicit_plus) view.remove_prefix(1);
  if (view.empty() || (explicit_plus && (view.front() == '+' || view.front() == '-'))) {
    return std::nullopt;
  }
  double value = 0;
  const char* end = view.data() + view.size();
  const auto [ptr, ec] = std::from_chars(view.data(), end, value, std::chars_format::general);
  if (ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    return std::nullopt;
  }
  // Beyond the range of a double ("1e400"): strtod's infinity, reported as not finite; below
  // it ("1e-400"): strtod's 0 or subnormal, as any reader of decimal numbers makes of it.
  if (ec == std::errc::result_out_of_range) value = std::strtod(std::string(view).c_str(), nullptr);
  return value;
}

bool is_yaml_non_finite(const std::string& text) {
  static const std::set<std::string> kSpellings = {".inf",  ".Inf",  ".INF",  "+.inf",
                                                   "+.Inf", "+.INF", "-.inf", "-.Inf",
                                                   "-.INF", ".nan",  ".NaN",  ".NAN"};
  return kSpellings.contains(text);
}

void Reporter::error(const DocumentMark& mark, const std::string& field,
                     const std::string& message) {
  Diagnostic diagnostic;
  diagnostic.file = file_;
  if (!mark.is_null()) {
    diagnostic.line = mark.line + 1;
    diagnostic.column = mark.column + 1;
  }
  diagnostic.field = field;
  diagnostic.message = message;
  add(std::move(diagnostic));
}

void Reporter::add(Diagnostic diagnostic) {
  ++count_;
  if (diagnostics_.size() < limits::kMaxProblems) {
    reported_fields_.insert(diagnostic.field);
    diagnostics_.push_back(std::move(diagnostic));
  } else if (!first_unlisted_) {
    first_unlisted_ = std::move(diagnostic);
  }
}

void Reporter::amend(const std::function<void(Diagnostic&)>& change) {
  for (Diagnostic& d : diagnostics_) change(d);
  if (first_unlisted_) change(*first_unlisted_);
}

void Reporter::unread(const std::string& field) {
  if (count_ <= limits::kMaxProblems) unread_fields_.insert(field);
}

bool Reporter::settled(std::string_view field) const {
  if (reported_fields_.contains(field) || unread_fields_.contains(field)) return true;
  // Each enclosing value: the path up to a '.' or a '[' ("vehicles[0].geometry" of
  // "vehicles[0].geometry.length"); the root (the empty path) is not one.
  for (std::size_t at = field.size(); at-- > 1;) {
    if ((field[at] == '.' || field[at] == '[') && unread_fields_.contains(field.substr(0, at))) {
      return true;
    }
  }
  return false;
}

std::size_t Reporter::unlisted() const { return count_ - std::min(count_, limits::kMaxProblems); }

std::vector<Diagnostic> Reporter::take() {
  // The case's own problems by position, then those of a file it names (a site's survey).
  std::stable_sort(diagnostics_.begin(), diagnostics_.end(),
                   [this](const Diagnostic& a, const Diagnostic& b) {
                     return std::tuple(a.file != file_, a.line, a.column) <
                            std::tuple(b.file != file_, b.line, b.column);
                   });
  if (first_unlisted_) {
    first_unlisted_->field.clear();
    first_unlisted_->message = "and " + std::to_string(count_ - diagnostics_.size()) +
                               " more problems from here on, not listed (at most " +
                               std::to_string(limits::kMaxProblems) + " are)";
    diagnostics_.push_back(std::move(*first_unlisted_));
  }
  return std::move(diagnostics_);
}

DocumentMark mark_of(const DocumentNode& node, const DocumentMark& fallback) {
  if (node.IsNull() || node.Mark().is_null()) return fallback;
  return node.Mark();
}

Field element(const Field& sequence, std::size_t index) {
  const DocumentNode item = sequence.node[index];
  return Field{item, index_path(sequence.path, index), mark_of(item, sequence.mark)};
}

MapFields::MapFields(Reporter& reporter, const Field& map) : reporter_(reporter), map_(map) {
  // Reserved: the index holds views of the entries' keys, which must not move.
  entries_.reserve(map.node.size());
  index_.reserve(map.node.size());
  for (const auto& key_value : map.node) {
    const DocumentNode key = key_value.first;
    const DocumentNode value_node = key_value.second;
    if (!key.IsScalar()) {
      reporter_.error(mark_of(key, map.mark), map.path, "keys must be plain names");
      continue;
    }
    const std::string name = key.Scalar();
    Field value{value_node, join_path(map.path, name), mark_of(value_node, key.Mark())};
    if (const Entry* earlier = find(name)) {
      reporter_.error(key.Mark(), value.path,
                      "duplicate key '" + name + "' (first at line " +
                          std::to_string(earlier->key_mark.line + 1) +
                          "); each key may appear once");
      continue;
    }
    entries_.push_back(Entry{name, key.Mark(), std::move(value)});
    index_.emplace(entries_.back().key, entries_.size() - 1);
  }
}

std::optional<Field> MapFields::optional(std::string_view key) {
  known_.emplace_back(key);
  if (const Entry* entry = find(key)) return entry->value;
  return std::nullopt;
}

std::optional<Field> MapFields::required(std::string_view key) {
  std::optional<Field> field = optional(key);
  if (!field) {
    const std::string path = join_path(map_.path, key);
    reporter_.error(map_.mark, path, "required field is missing");
    reporter_.unread(path);
  }
  return field;
}

void MapFields::finish(std::string_view noun) {
  for (const Entry& entry : entries_) {
    if (is_extension_key(entry.key)) continue;
    if (std::find(known_.begin(), known_.end(), entry.key) != known_.end()) continue;
    std::string message = "unknown " + std::string(noun) + " '" + entry.key + "'";
    std::string closest;
    std::size_t closest_distance = 3;
    for (const std::string& candidate : known_) {
      const std::size_t distance = edit_distance(entry.key, candidate);
      if (distance < closest_distance) {
        closest_distance = distance;
        closest = candidate;
      }
    }
    if (!closest.empty()) message += " (did you mean '" + closest + "'?)";
    if (known_.empty()) {
      message += "; nothing is expected here";
    } else {
      message += "; expected one of: " + comma_list(known_);
    }
    reporter_.error(entry.key_mark, entry.value.path, message);
  }
}

// Hashed: a map may have many keys (`x-...` keys are free), and each is looked up once when
// read and once for its duplicates.
const MapFields::Entry* MapFields::find(std::string_view key) const {
  const auto found = index_.find(key);
  return found == index_.end() ? nullptr : &entries_[found->second];
}

std::optional<int> wheel_index(std::string_view name) {
  for (int wheel = 0; wheel < kWheelCount; ++wheel) {
    if (kWheelNames[static_cast<std::size_t>(wheel)] == name) return wheel;
  }
  return std::nullopt;
}

std::optional<Side> side_from_name(std::string_view name) {
  for (std::size_t side = 0; side < kSideNames.size(); ++side) {
    if (kSideNames[side] == name) return static_cast<Side>(side);
  }
  return std::nullopt;
}

std::optional<CrushEnd> crush_end_from_name(std::string_view name) {
  for (std::size_t end = 0; end < kCrushEndNames.size(); ++end) {
    if (kCrushEndNames[end] == name) return static_cast<CrushEnd>(end);
  }
  return std::nullopt;
}

// A problem of the model's rules located at its field, its value quoted as the file writes it
// ("got -5 lb", not the SI "got -2.26796 kg"), as the reader quotes the values of its own.
Diagnostic rule_diagnostic(const CaseFile& case_file, Problem problem) {
  constexpr std::string_view kGot = ", got ";
  const DocumentNode node = case_file.document->find(problem.field);
  const std::size_t got = problem.message.rfind(kGot);
  if (node.IsScalar() && got != std::string::npos) {
    problem.message = problem.message.substr(0, got + kGot.size()) + node.Scalar();
  }
  return case_file.diagnostic(problem.field, std::move(problem.message));
}

void CaseParser::error(const Field& field, const std::string& message) {
  reporter_.error(field.mark, field.path, message);
}

void CaseParser::error(const Quantity& quantity, const std::string& message) {
  reporter_.error(quantity.mark, quantity.path, message);
}

bool CaseParser::expect_map(const Field& field, std::string_view what) {
  if (field.node.IsMap()) return true;
  error(field, "expected " + std::string(what) + ", got " + node_kind(field.node));
  reporter_.unread(field.path);
  return false;
}

bool CaseParser::expect_sequence(const Field& field, std::string_view what) {
  if (field.node.IsSequence()) return true;
  error(field, "expected " + std::string(what) + ", got " + node_kind(field.node));
  reporter_.unread(field.path);
  return false;
}

std::optional<std::string> CaseParser::read_text(const Field& field) {
  if (field.node.IsScalar()) return field.node.Scalar();
  error(field, "expected text, got " + node_kind(field.node));
  return std::nullopt;
}

std::optional<std::int64_t> CaseParser::read_integer(const Field& field) {
  if (field.node.IsScalar()) {
    const std::string& text = field.node.Scalar();
    std::int64_t value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec == std::errc() && ptr == end) return value;
  }
  error(field, "expected a whole number, got " + node_kind(field.node));
  return std::nullopt;
}

std::optional<Quantity> CaseParser::read_quantity(const Field& field, Dimension dimension) {
  const std::string expected =
      dimension == Dimension::Dimensionless
          ? std::string("a number")
          : dimension_with_article(dimension) + ": a number, or text such as \"<number> <unit>\"";
  if (!field.node.IsScalar()) {
    error(field, "expected " + expected + "; got " + node_kind(field.node));
    return std::nullopt;
  }
  const std::string& text = field.node.Scalar();
  Quantity quantity{0, text, field.path, field.mark};
  units_written_.add(field.path, text, dimension);  // for the unit hints (unit_hints.h)
  if (const std::optional<double> number = plain_number(text)) {
    if (!std::isfinite(*number)) {
      // "1e400" is a number too large for any arithmetic; "inf" and "nan" are not numbers.
      const bool written_in_digits = text.find_first_of("0123456789") != std::string::npos;
      error(field, "must be a finite number, got " + text +
                       (written_in_digits ? " (beyond the range of a double, about 1.8e308)" : ""));
      return std::nullopt;
    }
    quantity.value = plain_to_si(dimension, *number);
    return within_limit(quantity, dimension);
  }
  if (is_yaml_non_finite(text)) {
    error(field, "must be a finite number, got " + text);
    return std::nullopt;
  }
  const QuantityResult parsed = parse_quantity(text, dimension);
  if (!parsed.value_si) {
    error(field, parsed.problem->message);
    return std::nullopt;
  }
  quantity.value = *parsed.value_si;
  return within_limit(quantity, dimension);
}

// Every quantity within the magnitude of its dimension (core/limits.h).
std::optional<Quantity> CaseParser::within_limit(const Quantity& quantity, Dimension dimension) {
  const double limit = quantity_limit(dimension);
  if (std::abs(quantity.value) <= limit) return quantity;
  error(quantity, "out of range: " + dimension_with_article(dimension) + " may be at most " +
                      si_text(limit, dimension) + " in magnitude, got " + quantity.written);
  return std::nullopt;
}

std::optional<Quantity> CaseParser::optional_quantity(MapFields& map, std::string_view key,
                                                      Dimension dimension) {
  if (const auto field = map.optional(key)) return read_quantity(*field, dimension);
  return std::nullopt;
}

std::optional<Quantity> CaseParser::required_quantity(MapFields& map, std::string_view key,
                                                      Dimension dimension) {
  if (const auto field = map.required(key)) return read_quantity(*field, dimension);
  return std::nullopt;
}

// Optional quantity; stores the SI value in `target` when given (its range is the rules'), and
// kUnread when given but not readable.
void CaseParser::read_value(MapFields& map, std::string_view key, Dimension dimension,
                            double* target) {
  if (const auto field = map.optional(key)) {
    const auto quantity = read_quantity(*field, dimension);
    *target = quantity ? quantity->value : kUnread;
  }
}

// Required quantity; stores the SI value in `target` (its range is the rules'), and kUnread when
// missing or not readable.
void CaseParser::read_required_value(MapFields& map, std::string_view key, Dimension dimension,
                                     double* target) {
  const auto quantity = required_quantity(map, key, dimension);
  *target = quantity ? quantity->value : kUnread;
}

std::optional<Vec2> CaseParser::read_point(const Field& field) {
  if (!field.node.IsSequence() || field.node.size() != 2) {
    error(field, "expected a point [x, y], got " + node_kind(field.node));
    return std::nullopt;
  }
  const auto x = read_quantity(element(field, 0), Dimension::Length);
  const auto y = read_quantity(element(field, 1), Dimension::Length);
  if (!x || !y) return std::nullopt;
  return Vec2(x->value, y->value);
}

// A list of at most `limit` entries (core/limits.h: each is looked at every step or every
// evaluation of a fit); false (reported) when longer.
bool CaseParser::within_count(const Field& list, std::size_t limit, std::string_view what) {
  if (list.node.size() <= limit) return true;
  error(list, "at most " + std::to_string(limit) + " " + std::string(what) + ", got " +
                  std::to_string(list.node.size()));
  reporter_.unread(list.path);
  return false;
}

std::vector<Vec2> CaseParser::read_points(const Field& field, std::size_t limit) {
  std::vector<Vec2> points;
  if (!expect_sequence(field, "a list of points [[x, y], ...]")) return points;
  if (!within_count(field, limit, "points")) return points;
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    if (const auto point = read_point(element(field, i))) points.push_back(*point);
  }
  return points;
}

// A table [[t, value], ...] with non-decreasing times (the values' ranges are the rules'). Every
// row is kept, a time or value that is not read as kUnread, so that the rows keep the file's
// indices.
TimeTable CaseParser::read_table(const Field& field, Dimension value_dimension) {
  TimeTable table;
  if (!expect_sequence(field, "a table [[t, value], ...]")) return table;
  if (!within_count(field, limits::kMaxTableRows, "rows")) return table;
  std::optional<Quantity> previous_time;
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const Field row = element(field, i);
    table.times.push_back(kUnread);
    table.values.push_back(kUnread);
    if (!row.node.IsSequence() || row.node.size() != 2) {
      error(row, "each row must be [t, value], got " + node_kind(row.node));
      reporter_.unread(row.path);
      continue;
    }
    const auto time = read_quantity(element(row, 0), Dimension::Time);
    const auto value = read_quantity(element(row, 1), value_dimension);
    if (value) table.values.back() = value->value;
    if (!time) continue;
    table.times.back() = time->value;
    if (previous_time && time->value < previous_time->value) {
      error(row, "times must not decrease: t = " + time->written +
                     " comes after t = " + previous_time->written);
    }
    previous_time = time;
  }
  return table;
}

// The index of the vehicle named by the required `vehicle` key, or nullopt (reported).
std::optional<int> CaseParser::read_vehicle_reference(MapFields& map) {
  const auto field = map.required("vehicle");
  if (!field) return std::nullopt;
  const auto id = read_text(*field);
  if (!id) return std::nullopt;
  const int index = scenario_.vehicle_index(*id);
  if (index < 0) {
    // Without a vehicles list every reference would fail; that is reported once, there.
    if (vehicles_listed_) {
      error(*field, "no vehicle '" + *id + "' in vehicles" + defined_vehicles());
    } else {
      reporter_.unread(field->path);
    }
    return std::nullopt;
  }
  return index;
}

std::string CaseParser::defined_vehicles() const {
  std::vector<std::string> ids;
  for (const Vehicle& vehicle : scenario_.vehicles) {
    if (!vehicle.id.empty()) ids.push_back(vehicle.id);
  }
  if (ids.empty()) return "";
  return " (defined: " + comma_list(ids) + ")";
}

std::optional<bool> CaseParser::read_bool(const Field& field) {
  if (field.node.IsScalar()) {
    const std::string& text = field.node.Scalar();
    if (text == "true") return true;
    if (text == "false") return false;
  }
  error(field, "expected true or false, got " + node_kind(field.node));
  return std::nullopt;
}

// A seed at `field`: a whole number >= 0 (its type is unsigned), or nullopt (reported). The
// rule is every seed's (fit/fit_spec.h seed_from_text, which `--seed` and a manifest's `seed=`
// follow too); a whole number it refuses is a negative one.
std::optional<std::uint64_t> CaseParser::read_seed(const Field& field) {
  if (!read_integer(field)) return std::nullopt;
  const std::optional<std::uint64_t> seed = seed_from_text(field.node.Scalar());
  if (!seed) error(field, "must be >= 0, got " + field.node.Scalar());
  return seed;
}

// A whole number as an int: one beyond an int's range as the nearest it holds, which is beyond
// any limit of the rules too (they quote the file's text, not this).
int saturated_int(std::int64_t value) {
  return static_cast<int>(std::clamp<std::int64_t>(value, std::numeric_limits<int>::min(),
                                                   std::numeric_limits<int>::max()));
}

}  // namespace smacfit::case_reading

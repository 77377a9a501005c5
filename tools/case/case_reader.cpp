#include "tools/case/case_reader.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "core/limits.h"
#include "core/structure.h"
#include "core/units.h"
#include "fit/fitter.h"
#include "tools/case/case_document.h"
#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"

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

namespace {

constexpr std::string_view kFormat = "smacfit/1";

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

// Collects diagnostics; also remembers which fields already have one.
class Reporter {
 public:
  explicit Reporter(std::string file) : file_(std::move(file)) {}

  void error(const DocumentMark& mark, const std::string& field, const std::string& message) {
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

  // At most limits::kMaxProblems are kept; the first one past them stands for the others.
  void add(Diagnostic diagnostic) {
    ++count_;
    if (diagnostics_.size() < limits::kMaxProblems) {
      reported_fields_.insert(diagnostic.field);
      diagnostics_.push_back(std::move(diagnostic));
    } else if (!first_unlisted_) {
      first_unlisted_ = std::move(diagnostic);
    }
  }

  bool has_reported(const std::string& field) const { return reported_fields_.contains(field); }
  std::size_t count() const { return count_; }
  // The problems past limits::kMaxProblems, counted but not listed.
  std::size_t unlisted() const { return count_ - std::min(count_, limits::kMaxProblems); }

  std::vector<Diagnostic> take() {
    std::stable_sort(diagnostics_.begin(), diagnostics_.end(),
                     [](const Diagnostic& a, const Diagnostic& b) {
                       return std::pair(a.line, a.column) < std::pair(b.line, b.column);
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

 private:
  std::string file_;
  std::vector<Diagnostic> diagnostics_;
  std::set<std::string> reported_fields_;
  std::size_t count_ = 0;                     // every problem, listed or not
  std::optional<Diagnostic> first_unlisted_;  // the first past the limit
};

// A value in the document, with the path and position used in its diagnostics.
struct Field {
  DocumentNode node;
  std::string path;
  DocumentMark mark;  // of the value; of its key (or parent) when the value is empty
};

DocumentMark mark_of(const DocumentNode& node, const DocumentMark& fallback) {
  if (node.IsNull() || node.Mark().is_null()) return fallback;
  return node.Mark();
}

Field element(const Field& sequence, std::size_t index) {
  const DocumentNode item = sequence.node[index];
  return Field{item, index_path(sequence.path, index), mark_of(item, sequence.mark)};
}

// A quantity read from the document: its SI value and how the user wrote it.
struct Quantity {
  double value = 0;     // SI
  std::string written;  // as in the file, e.g. "-5" or "4621 lb"
  std::string path;
  DocumentMark mark;
};

// The entries of one YAML map. Fields are claimed by optional()/required(); finish() reports the
// entries nobody claimed (except `x-...` keys) as unknown.
class MapFields {
 public:
  MapFields(Reporter& reporter, const Field& map) : reporter_(reporter), map_(map) {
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

  const Field& self() const { return map_; }

  std::optional<Field> optional(std::string_view key) {
    known_.emplace_back(key);
    if (const Entry* entry = find(key)) return entry->value;
    return std::nullopt;
  }

  std::optional<Field> required(std::string_view key) {
    std::optional<Field> field = optional(key);
    if (!field) reporter_.error(map_.mark, join_path(map_.path, key), "required field is missing");
    return field;
  }

  bool has(std::string_view key) const { return find(key) != nullptr; }

  // Reports every key that no optional()/required() call asked for. `noun` names what the
  // keys are ("field", "wheel", "side", "vehicle id").
  void finish(std::string_view noun = "field") {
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

 private:
  struct Entry {
    std::string key;
    DocumentMark key_mark;
    Field value;
  };

  // Hashed: a map may have many keys (`x-...` keys are free), and each is looked up once when
  // read and once for its duplicates.
  const Entry* find(std::string_view key) const {
    const auto found = index_.find(key);
    return found == index_.end() ? nullptr : &entries_[found->second];
  }

  Reporter& reporter_;
  Field map_;
  std::vector<Entry> entries_;
  std::unordered_map<std::string_view, std::size_t> index_;  // key -> entry
  std::vector<std::string> known_;
};

// Which group keys a per-wheel map accepts besides the wheel names (LF RF LR RR, or a trailer's
// LT RT): none, `front`/`rear` (a vehicle's four wheels only), or `all`.
enum class WheelGroups { None, Axles, All };

// A trailer's wheels, the index of each in the Trailer arrays.
constexpr std::array<std::string_view, 2> kTrailerWheelNames = {"LT", "RT"};

template <std::size_t N>
std::string wheel_list(const std::array<std::string_view, N>& wheels) {
  std::string text;
  for (const std::string_view wheel : wheels) {
    text += (text.empty() ? "" : ", ") + std::string(wheel);
  }
  return text;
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

class CaseParser {
 public:
  CaseParser(Reporter& reporter, CaseFile& case_file)
      : reporter_(reporter),
        case_file_(case_file),
        scenario_(case_file.scenario),
        fit_(case_file.fit) {}

  void read_root(const Field& root) {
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
    validate_simulation();
    if (const auto constraints = map.optional("constraints")) read_constraints(*constraints);
    if (const auto evidence = map.optional("evidence")) read_evidence(*evidence);
    if (const auto fit = map.optional("fit")) read_fit(*fit);
    map.finish();
  }

 private:
  // ---- Diagnostics and basic values ------------------------------------------------------

  void error(const Field& field, const std::string& message) {
    reporter_.error(field.mark, field.path, message);
  }

  void error(const Quantity& quantity, const std::string& message) {
    reporter_.error(quantity.mark, quantity.path, message);
  }

  // Reports `requirement` (e.g. "must be > 0 kg") with the value as written, unless `holds`.
  bool require(const Quantity& quantity, bool holds, const std::string& requirement) {
    if (!holds) error(quantity, requirement + ", got " + quantity.written);
    return holds;
  }

  bool require_positive(const Quantity& quantity, Dimension dimension) {
    return require(quantity, quantity.value > 0, "must be > " + si_text(0, dimension));
  }

  bool require_non_negative(const Quantity& quantity, Dimension dimension) {
    return require(quantity, quantity.value >= 0, "must be >= " + si_text(0, dimension));
  }

  // > 0, and within [low, high] (core/limits.h): a value outside is not any real vehicle's,
  // and would take the arithmetic out of the finite range.
  bool require_positive_within(const Quantity& quantity, double low, double high,
                               Dimension dimension) {
    if (!require_positive(quantity, dimension)) return false;
    return require(
        quantity, quantity.value >= low && quantity.value <= high,
        "must be between " + si_text(low, dimension) + " and " + si_text(high, dimension));
  }

  bool require_body_length(const Quantity& quantity) {
    return require_positive_within(quantity, limits::kMinBodyLength, limits::kMaxBodyLength,
                                   Dimension::Length);
  }

  bool expect_map(const Field& field, std::string_view what) {
    if (field.node.IsMap()) return true;
    error(field, "expected " + std::string(what) + ", got " + node_kind(field.node));
    return false;
  }

  bool expect_sequence(const Field& field, std::string_view what) {
    if (field.node.IsSequence()) return true;
    error(field, "expected " + std::string(what) + ", got " + node_kind(field.node));
    return false;
  }

  std::optional<std::string> read_text(const Field& field) {
    if (field.node.IsScalar()) return field.node.Scalar();
    error(field, "expected text, got " + node_kind(field.node));
    return std::nullopt;
  }

  std::optional<std::int64_t> read_integer(const Field& field) {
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

  std::optional<Quantity> read_quantity(const Field& field, Dimension dimension) {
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
    if (const std::optional<double> number = plain_number(text)) {
      if (!std::isfinite(*number)) {
        // "1e400" is a number too large for any arithmetic; "inf" and "nan" are not numbers.
        const bool written_in_digits = text.find_first_of("0123456789") != std::string::npos;
        error(field,
              "must be a finite number, got " + text +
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
      error(field, parsed.error);
      return std::nullopt;
    }
    quantity.value = *parsed.value_si;
    return within_limit(quantity, dimension);
  }

  // Every quantity within the magnitude of its dimension (core/limits.h).
  std::optional<Quantity> within_limit(const Quantity& quantity, Dimension dimension) {
    const double limit = quantity_limit(dimension);
    if (std::abs(quantity.value) <= limit) return quantity;
    error(quantity, "out of range: " + dimension_with_article(dimension) + " may be at most " +
                        si_text(limit, dimension) + " in magnitude, got " + quantity.written);
    return std::nullopt;
  }

  std::optional<Quantity> optional_quantity(MapFields& map, std::string_view key,
                                            Dimension dimension) {
    if (const auto field = map.optional(key)) return read_quantity(*field, dimension);
    return std::nullopt;
  }

  std::optional<Quantity> required_quantity(MapFields& map, std::string_view key,
                                            Dimension dimension) {
    if (const auto field = map.required(key)) return read_quantity(*field, dimension);
    return std::nullopt;
  }

  // Optional quantity that must be > 0; stores the SI value in `target` when given.
  void read_positive(MapFields& map, std::string_view key, Dimension dimension, double* target) {
    if (const auto quantity = optional_quantity(map, key, dimension)) {
      require_positive(*quantity, dimension);
      *target = quantity->value;
    }
  }

  std::optional<Vec2> read_point(const Field& field) {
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
  bool within_count(const Field& list, std::size_t limit, std::string_view what) {
    if (list.node.size() <= limit) return true;
    error(list, "at most " + std::to_string(limit) + " " + std::string(what) + ", got " +
                    std::to_string(list.node.size()));
    return false;
  }

  std::vector<Vec2> read_points(const Field& field, std::size_t limit = limits::kMaxPoints) {
    std::vector<Vec2> points;
    if (!expect_sequence(field, "a list of points [[x, y], ...]")) return points;
    if (!within_count(field, limit, "points")) return points;
    for (std::size_t i = 0; i < field.node.size(); ++i) {
      if (const auto point = read_point(element(field, i))) points.push_back(*point);
    }
    return points;
  }

  // A table [[t, value], ...] with non-decreasing times; `check` validates each value.
  TimeTable read_table(const Field& field, Dimension value_dimension,
                       const std::function<void(const Quantity&)>& check) {
    TimeTable table;
    if (!expect_sequence(field, "a table [[t, value], ...]")) return table;
    if (!within_count(field, limits::kMaxTableRows, "rows")) return table;
    std::optional<Quantity> previous_time;
    for (std::size_t i = 0; i < field.node.size(); ++i) {
      const Field row = element(field, i);
      if (!row.node.IsSequence() || row.node.size() != 2) {
        error(row, "each row must be [t, value], got " + node_kind(row.node));
        continue;
      }
      const auto time = read_quantity(element(row, 0), Dimension::Time);
      const auto value = read_quantity(element(row, 1), value_dimension);
      if (value) check(*value);
      if (!time || !value) continue;
      if (previous_time && time->value < previous_time->value) {
        error(row, "times must not decrease: t = " + time->written +
                       " comes after t = " + previous_time->written);
      }
      previous_time = time;
      table.times.push_back(time->value);
      table.values.push_back(value->value);
    }
    return table;
  }

  // A map keyed by wheel (`wheels`: a vehicle's kWheelNames or a trailer's kTrailerWheelNames;
  // and `front`/`rear` or `all` where allowed); group keys are applied first, wheel keys
  // override them whatever their order in the file.
  template <class T, std::size_t N, class ReadValue>
  std::array<std::optional<T>, N> read_per_wheel(const Field& field,
                                                 const std::array<std::string_view, N>& wheels,
                                                 WheelGroups groups, ReadValue read_value) {
    static_assert(N <= static_cast<std::size_t>(kWheelCount));
    std::array<std::optional<T>, N> values{};
    const std::string wheel_map = "wheels {" + wheel_list(wheels) + "}";
    std::string expected = "a map of " + wheel_map;
    if (groups == WheelGroups::Axles) expected = "a map {front, rear} or of " + wheel_map;
    if (groups == WheelGroups::All) expected = "a map {all} or of " + wheel_map;
    if (!expect_map(field, expected)) return values;
    MapFields map(reporter_, field);
    if (groups == WheelGroups::All) {
      if (const auto all = map.optional("all")) {
        if (const std::optional<T> value = read_value(*all)) values.fill(value);
      }
    }
    if (groups == WheelGroups::Axles) {
      for (const bool front : {true, false}) {
        if (const auto axle = map.optional(front ? "front" : "rear")) {
          if (const std::optional<T> value = read_value(*axle)) {
            for (std::size_t wheel = 0; wheel < N; ++wheel) {
              if (is_front(static_cast<int>(wheel)) == front) values[wheel] = value;
            }
          }
        }
      }
    }
    for (std::size_t wheel = 0; wheel < N; ++wheel) {
      if (const auto specific = map.optional(wheels[wheel])) {
        if (const std::optional<T> value = read_value(*specific)) values[wheel] = value;
      }
    }
    map.finish("wheel");
    return values;
  }

  // A quantity > 0 (`strictly_positive`) or >= 0, as one wheel's value.
  std::optional<double> read_wheel_quantity(const Field& field, Dimension dimension,
                                            bool strictly_positive) {
    const auto quantity = read_quantity(field, dimension);
    if (!quantity) return std::nullopt;
    if (strictly_positive) {
      require_positive(*quantity, dimension);
    } else {
      require_non_negative(*quantity, dimension);
    }
    return quantity->value;
  }

  template <std::size_t N = kWheelCount>
  std::array<std::optional<double>, N> read_wheel_quantities(
      const Field& field, WheelGroups groups, Dimension dimension, bool strictly_positive,
      const std::array<std::string_view, N>& wheels = kWheelNames) {
    return read_per_wheel<double>(
        field, wheels, groups, [&](const Field& value_field) -> std::optional<double> {
          return read_wheel_quantity(value_field, dimension, strictly_positive);
        });
  }

  // The index of the vehicle named by the required `vehicle` key, or nullopt (reported).
  std::optional<int> read_vehicle_reference(MapFields& map) {
    const auto field = map.required("vehicle");
    if (!field) return std::nullopt;
    const auto id = read_text(*field);
    if (!id) return std::nullopt;
    const int index = scenario_.vehicle_index(*id);
    if (index < 0) {
      // Without a vehicles list every reference would fail; that is reported once, there.
      if (vehicles_listed_) {
        error(*field, "no vehicle '" + *id + "' in vehicles" + defined_vehicles());
      }
      return std::nullopt;
    }
    return index;
  }

  std::string defined_vehicles() const {
    std::vector<std::string> ids;
    for (const Vehicle& vehicle : scenario_.vehicles) {
      if (!vehicle.id.empty()) ids.push_back(vehicle.id);
    }
    if (ids.empty()) return "";
    return " (defined: " + comma_list(ids) + ")";
  }

  // ---- surface ---------------------------------------------------------------------------

  void read_surface(const Field& field) {
    if (!expect_map(field, "a map {friction, zones}")) return;
    MapFields map(reporter_, field);
    Surface& surface = scenario_.surface;
    if (const auto friction = optional_quantity(map, "friction", Dimension::Dimensionless)) {
      require_non_negative(*friction, Dimension::Dimensionless);
      surface.friction = friction->value;
    }
    if (const auto decrement =
            optional_quantity(map, "friction_decrement", Dimension::InverseSpeed)) {
      require_non_negative(*decrement, Dimension::InverseSpeed);
      surface.speed_decrement = decrement->value;
    }
    if (const auto zones = map.optional("zones")) {
      if (expect_sequence(*zones, "a list of zones")) {
        if (within_count(*zones, limits::kMaxZones, "zones")) {
          for (std::size_t i = 0; i < zones->node.size(); ++i) read_zone(element(*zones, i));
        }
      }
    }
    map.finish();
  }

  void read_zone(const Field& field) {
    if (!expect_map(field, "a zone {name, friction, polygon | half_plane}")) return;
    MapFields map(reporter_, field);
    FrictionZone zone;
    if (const auto name = map.optional("name")) zone.name = read_text(*name).value_or("");
    if (const auto friction = required_quantity(map, "friction", Dimension::Dimensionless)) {
      require_non_negative(*friction, Dimension::Dimensionless);
      zone.friction = friction->value;
    }
    const auto polygon = map.optional("polygon");
    const auto half_plane = map.optional("half_plane");
    if (polygon && half_plane) {
      error(*half_plane, "give either polygon or half_plane, not both");
    } else if (!polygon && !half_plane) {
      error(field, "needs either polygon or half_plane");
    }
    if (polygon) {
      zone.kind = FrictionZone::Kind::Polygon;
      const std::size_t written = polygon->node.IsSequence() ? polygon->node.size() : 0;
      zone.polygon = read_points(*polygon, limits::kMaxPolygonPoints);
      if (polygon->node.IsSequence() && written < 3) {
        error(*polygon, "needs at least 3 points, got " + std::to_string(written));
      }
    } else if (half_plane) {
      zone.kind = FrictionZone::Kind::HalfPlane;
      read_half_plane(*half_plane, zone);
    }
    map.finish();
    scenario_.surface.zones.push_back(std::move(zone));
  }

  void read_half_plane(const Field& field, FrictionZone& zone) {
    if (!expect_map(field, "a map {through: [[x, y], [x, y]], side: right | left}")) return;
    MapFields map(reporter_, field);
    if (const auto through = map.required("through")) {
      if (through->node.IsSequence() && through->node.size() == 2) {
        const auto from = read_point(element(*through, 0));
        const auto to = read_point(element(*through, 1));
        if (from && to) {
          zone.line_from = *from;
          zone.line_to = *to;
          if (*from == *to) {
            error(*through, "the two points must differ, got (" + number_text(from->x()) + ", " +
                                number_text(from->y()) + ") twice");
          }
        }
      } else {
        error(*through, "expected two points [[x, y], [x, y]], got " + node_kind(through->node));
      }
    }
    if (const auto side = map.required("side")) {
      if (const auto text = read_text(*side)) {
        if (*text == "right" || *text == "left") {
          zone.right_side = *text == "right";
        } else {
          error(*side, "unknown side '" + *text + "'; expected right or left");
        }
      }
    }
    map.finish();
  }

  // ---- vehicles --------------------------------------------------------------------------

  void read_vehicles(const Field& field) {
    if (!expect_sequence(field, "a list of vehicles")) return;
    vehicles_listed_ = true;
    if (field.node.size() == 0) error(field, "needs at least one vehicle");
    if (field.node.size() > limits::kMaxVehicles) {
      error(field, "at most " + std::to_string(limits::kMaxVehicles) +
                       " vehicles and objects (every pair is checked for contact), got " +
                       std::to_string(field.node.size()));
      return;
    }
    for (std::size_t i = 0; i < field.node.size(); ++i) {
      Vehicle vehicle;
      read_vehicle(element(field, i), vehicle);
      scenario_.vehicles.push_back(std::move(vehicle));
    }
  }

  void read_vehicle(const Field& field, Vehicle& vehicle) {
    if (!expect_map(field, "a vehicle {id, mass, yaw_inertia, geometry, ...}")) return;
    MapFields map(reporter_, field);
    if (const auto id_field = map.required("id")) {
      if (const auto id = read_text(*id_field)) {
        const int earlier = scenario_.vehicle_index(*id);
        if (id->empty()) {
          error(*id_field, "must not be empty");
        } else if (earlier >= 0) {
          error(*id_field, "duplicate vehicle id '" + *id + "' (also vehicles[" +
                               std::to_string(earlier) + "])");
        } else {
          vehicle.id = *id;
        }
      }
    }
    if (const auto description = map.optional("description")) {
      vehicle.description = read_text(*description).value_or("");
    }
    if (const auto fixed = map.optional("fixed")) vehicle.fixed = read_bool(*fixed).value_or(false);
    if (vehicle.fixed) {
      read_fixed_object(map, vehicle);
      return;
    }
    if (const auto mass = required_quantity(map, "mass", Dimension::Mass)) {
      require_positive_within(*mass, limits::kMinMass, limits::kMaxMass, Dimension::Mass);
      vehicle.mass = mass->value;
    }
    if (const auto inertia = required_quantity(map, "yaw_inertia", Dimension::YawInertia)) {
      require_positive_within(*inertia, limits::kMinYawInertia, limits::kMaxYawInertia,
                              Dimension::YawInertia);
      vehicle.yaw_inertia = inertia->value;
    }
    if (const auto geometry = map.required("geometry")) read_geometry(*geometry, vehicle.geometry);
    if (const auto tires = map.optional("tires")) read_tires(*tires, vehicle.tires);
    if (const auto structure = map.optional("structure")) {
      vehicle.structure = read_structure(*structure);
    }
    if (const auto controls = map.optional("controls")) read_controls(*controls, vehicle.controls);
    if (const auto changes = map.optional("changes")) read_changes(*changes, vehicle.changes);
    if (const auto steering = map.optional("steering")) read_steering(*steering, vehicle.steering);
    if (const auto transfer = map.optional("weight_transfer")) {
      read_weight_transfer(*transfer, vehicle.weight_transfer);
    }
    if (const auto trailer = map.optional("trailer")) {
      vehicle.trailer = read_trailer(*trailer, vehicle.geometry);
    }
    map.finish();
  }

  // A fixed object (barrier, wall, pole): immovable, so no mass, inertia, tires or controls;
  // its outline is a rectangle (length along its x axis, width), the CG taken at its centre
  // unless cg_to_front is given; without a structure it is rigid.
  void read_fixed_object(MapFields& map, Vehicle& vehicle) {
    for (const char* key : {"mass", "yaw_inertia", "tires", "controls", "changes", "steering",
                            "weight_transfer", "trailer"}) {
      if (const auto field = map.optional(key)) {
        error(*field, "a fixed object (fixed: true) is immovable and takes no " + std::string(key));
      }
    }
    if (const auto geometry = map.required("geometry")) {
      if (expect_map(*geometry, "a map {length, width, cg_to_front}")) {
        MapFields fields(reporter_, *geometry);
        const auto length = required_quantity(fields, "length", Dimension::Length);
        const auto width = required_quantity(fields, "width", Dimension::Length);
        if (length && require_body_length(*length)) {
          vehicle.geometry.length = length->value;
          vehicle.geometry.cg_to_front = 0.5 * length->value;
        }
        if (width && require_body_length(*width)) {
          vehicle.geometry.width = width->value;
        }
        if (const auto front = optional_quantity(fields, "cg_to_front", Dimension::Length)) {
          if (length && require(*front, front->value > 0 && front->value < length->value,
                                "must be > 0 m and < length (" +
                                    si_text(length->value, Dimension::Length) + ")")) {
            vehicle.geometry.cg_to_front = front->value;
          }
        }
        fields.finish();
      }
    }
    if (const auto structure = map.optional("structure")) {
      vehicle.structure = read_structure(*structure);
    }
    map.finish();
  }

  std::optional<bool> read_bool(const Field& field) {
    if (field.node.IsScalar()) {
      const std::string& text = field.node.Scalar();
      if (text == "true") return true;
      if (text == "false") return false;
    }
    error(field, "expected true or false, got " + node_kind(field.node));
    return std::nullopt;
  }

  void read_geometry(const Field& field, Geometry& geometry) {
    if (!expect_map(field,
                    "a map {length, width, cg_to_front, wheelbase, cg_to_front_axle, "
                    "track}")) {
      return;
    }
    constexpr Dimension kLength = Dimension::Length;
    MapFields map(reporter_, field);
    const auto length = required_quantity(map, "length", kLength);
    const auto width = required_quantity(map, "width", kLength);
    const auto cg_to_front = required_quantity(map, "cg_to_front", kLength);
    const auto wheelbase = required_quantity(map, "wheelbase", kLength);
    const auto cg_to_front_axle = required_quantity(map, "cg_to_front_axle", kLength);
    const bool length_ok = length && require_body_length(*length);
    if (width) require_body_length(*width);
    const bool wheelbase_ok = wheelbase && require_body_length(*wheelbase);
    if (wheelbase_ok && length_ok) {
      require(*wheelbase, wheelbase->value <= length->value,
              "must not exceed length (" + si_text(length->value, kLength) + ")");
    }
    bool cg_ok = false;
    if (cg_to_front) {
      if (length_ok) {
        cg_ok = require(*cg_to_front, cg_to_front->value > 0 && cg_to_front->value < length->value,
                        "must be > 0 m and < length (" + si_text(length->value, kLength) + ")");
      } else {
        cg_ok = require_positive(*cg_to_front, kLength);
      }
    }
    if (cg_to_front_axle) {
      bool a_ok = false;
      if (wheelbase_ok) {
        a_ok =
            require(*cg_to_front_axle,
                    cg_to_front_axle->value > 0 && cg_to_front_axle->value < wheelbase->value,
                    "must be > 0 m and < wheelbase (" + si_text(wheelbase->value, kLength) + ")");
      } else {
        require_positive(*cg_to_front_axle, kLength);
      }
      // The axles must lie within the body: no negative overhang at either end.
      if (a_ok && cg_ok && length_ok && wheelbase->value <= length->value) {
        const double b = wheelbase->value - cg_to_front_axle->value;
        const double cg_to_rear = length->value - cg_to_front->value;
        require(*cg_to_front_axle, cg_to_front_axle->value <= cg_to_front->value,
                "puts the front axle ahead of the front bumper: must be <= cg_to_front (" +
                    si_text(cg_to_front->value, kLength) + ")");
        if (b > cg_to_rear) {
          error(*cg_to_front_axle, "puts the rear axle behind the rear bumper: CG to rear axle " +
                                       si_text(b, kLength) + " > CG to rear bumper " +
                                       si_text(cg_to_rear, kLength));
        }
      }
    }
    if (length) geometry.length = length->value;
    if (width) geometry.width = width->value;
    if (cg_to_front) geometry.cg_to_front = cg_to_front->value;
    if (wheelbase) geometry.wheelbase = wheelbase->value;
    if (cg_to_front_axle) geometry.cg_to_front_axle = cg_to_front_axle->value;

    const auto track = map.optional("track");
    const auto track_front = map.optional("track_front");
    const auto track_rear = map.optional("track_rear");
    if (track) {
      if (track_front || track_rear) {
        error(*track, "give either track or track_front and track_rear, not both");
      }
      if (const auto value = read_quantity(*track, kLength)) {
        require_body_length(*value);
        geometry.track_front = value->value;
        geometry.track_rear = value->value;
      }
    } else if (!track_front && !track_rear) {
      reporter_.error(field.mark, join_path(field.path, "track"),
                      "required field is missing (or give track_front and track_rear)");
    } else {
      const auto read_track = [&](const std::optional<Field>& value_field, std::string_view key,
                                  double* target) {
        if (!value_field) {
          reporter_.error(field.mark, join_path(field.path, key), "required field is missing");
        } else if (const auto value = read_quantity(*value_field, kLength)) {
          require_body_length(*value);
          *target = value->value;
        }
      };
      read_track(track_front, "track_front", &geometry.track_front);
      read_track(track_rear, "track_rear", &geometry.track_rear);
    }
    map.finish();
  }

  void read_tires(const Field& field, TireProperties& tires) {
    if (!expect_map(field,
                    "a map {cornering_stiffness, friction_multiplier, rolling_resistance}")) {
      return;
    }
    MapFields map(reporter_, field);
    if (const auto stiffness = map.optional("cornering_stiffness")) {
      tires.cornering_stiffness = read_wheel_quantities(*stiffness, WheelGroups::Axles,
                                                        Dimension::CorneringStiffness, true);
    }
    if (const auto multiplier = map.optional("friction_multiplier")) {
      const auto values =
          read_wheel_quantities(*multiplier, WheelGroups::None, Dimension::Dimensionless, false);
      for (std::size_t wheel = 0; wheel < kWheelCount; ++wheel) {
        if (values[wheel]) tires.friction_multiplier[wheel] = *values[wheel];
      }
    }
    if (const auto rolling =
            optional_quantity(map, "rolling_resistance", Dimension::Dimensionless)) {
      require(*rolling, rolling->value >= 0 && rolling->value < 1, "must be >= 0 and < 1");
      tires.rolling_resistance = rolling->value;
    }
    map.finish();
  }

  std::optional<Structure> read_structure(const Field& field) {
    if (!expect_map(field, "a map {kv, crash3, restitution}")) return std::nullopt;
    MapFields map(reporter_, field);
    Structure structure;
    const auto kv = map.optional("kv");
    const auto crash3 = map.optional("crash3");
    if (!kv && !crash3) error(field, "needs kv or crash3 (or both)");
    if (kv) {
      if (kv->node.IsMap()) {
        MapFields sides(reporter_, *kv);
        for (std::size_t side = 0; side < kSideNames.size(); ++side) {
          if (const auto value =
                  optional_quantity(sides, kSideNames[side], Dimension::ForcePerArea)) {
            require_positive_within(*value, limits::kMinStiffness,
                                    quantity_limit(Dimension::ForcePerArea),
                                    Dimension::ForcePerArea);
            structure.kv[side] = value->value;
          }
        }
        sides.finish("side");
      } else if (const auto value = read_quantity(*kv, Dimension::ForcePerArea)) {
        require_positive_within(*value, limits::kMinStiffness,
                                quantity_limit(Dimension::ForcePerArea), Dimension::ForcePerArea);
        structure.kv.fill(value->value);
      }
    }
    if (crash3 && expect_map(*crash3, "a map of sides {front, rear, left, right}")) {
      MapFields sides(reporter_, *crash3);
      for (std::size_t side = 0; side < kSideNames.size(); ++side) {
        if (const auto side_field = sides.optional(kSideNames[side])) {
          structure.crash3[side] = read_crash3_stiffness(*side_field);
        }
      }
      sides.finish("side");
    }
    if (const auto restitution = map.optional("restitution")) {
      read_restitution(*restitution, structure.restitution);
    }
    map.finish();
    return structure;
  }

  std::optional<Crash3Stiffness> read_crash3_stiffness(const Field& field) {
    if (!expect_map(field, "a map {A, B}")) return std::nullopt;
    MapFields map(reporter_, field);
    Crash3Stiffness stiffness;
    const auto a = required_quantity(map, "A", Dimension::ForcePerLength);
    const auto b = required_quantity(map, "B", Dimension::ForcePerArea);
    if (a) {
      require_non_negative(*a, Dimension::ForcePerLength);
      stiffness.A = a->value;
    }
    if (b) {
      require_positive_within(*b, limits::kMinStiffness, quantity_limit(Dimension::ForcePerArea),
                              Dimension::ForcePerArea);
      stiffness.B = b->value;
    }
    map.finish();
    if (!a || !b) return std::nullopt;
    return stiffness;
  }

  void read_restitution(const Field& field, Restitution& restitution) {
    if (field.node.IsScalar()) {
      const std::string& name = field.node.Scalar();
      if (name == "normal") {
        restitution = Restitution::normal();
      } else if (name == "plastic") {
        restitution = Restitution::plastic();
      } else if (name == "elastic") {
        restitution = Restitution::elastic();
      } else {
        error(field, "must be normal, plastic, elastic or {c0, c1, c2}, got '" + name + "'");
      }
      return;
    }
    if (!expect_map(field, "normal, plastic, elastic or a map {c0, c1, c2}")) return;
    MapFields map(reporter_, field);
    restitution = Restitution{};
    if (const auto c0 = required_quantity(map, "c0", Dimension::Dimensionless)) {
      require(*c0, c0->value >= 0 && c0->value <= 1, "C(0) = c0 must be in [0, 1]");
      restitution.c0 = c0->value;
    }
    if (const auto c1 = optional_quantity(map, "c1", Dimension::InverseLength)) {
      restitution.c1 = c1->value;
    }
    if (const auto c2 = optional_quantity(map, "c2", Dimension::InverseArea)) {
      restitution.c2 = c2->value;
    }
    map.finish();
  }

  void read_controls(const Field& field, Controls& controls) {
    if (!expect_map(field, "a map {steer, brake}")) return;
    MapFields map(reporter_, field);
    if (const auto steer = map.optional("steer")) {
      controls.steer = read_table(*steer, Dimension::Angle, [](const Quantity&) {});
    }
    if (const auto brake = map.optional("brake")) {
      const auto tables = read_brake_tables(*brake, kWheelNames);
      for (std::size_t wheel = 0; wheel < kWheelCount; ++wheel) {
        if (tables[wheel]) controls.brake[wheel] = *tables[wheel];
      }
    }
    map.finish();
  }

  // Brake tables [[t, fraction], ...] per wheel key or `all`, fractions in [0, 1].
  template <std::size_t N>
  std::array<std::optional<TimeTable>, N> read_brake_tables(
      const Field& field, const std::array<std::string_view, N>& wheels) {
    return read_per_wheel<TimeTable>(
        field, wheels, WheelGroups::All, [&](const Field& table_field) -> std::optional<TimeTable> {
          return read_table(table_field, Dimension::Dimensionless, [&](const Quantity& value) {
            require(value, value.value >= 0 && value.value <= 1, "must be in [0, 1]");
          });
        });
  }

  void read_changes(const Field& field, std::vector<PropertyChange>& changes) {
    if (!expect_sequence(field, "a list of changes [{time, tires}, ...]")) return;
    if (!within_count(field, limits::kMaxListEntries, "changes")) return;
    for (std::size_t i = 0; i < field.node.size(); ++i) {
      const Field item = element(field, i);
      if (!expect_map(item, "a change {time, tires}")) continue;
      MapFields map(reporter_, item);
      PropertyChange change;
      if (const auto time = required_quantity(map, "time", Dimension::Time)) {
        require_non_negative(*time, Dimension::Time);
        change.time = time->value;
      }
      if (const auto tires = map.optional("tires")) read_tire_change(*tires, change);
      map.finish();
      changes.push_back(change);
    }
    std::stable_sort(
        changes.begin(), changes.end(),
        [](const PropertyChange& a, const PropertyChange& b) { return a.time < b.time; });
  }

  void read_tire_change(const Field& field, PropertyChange& change) {
    if (!expect_map(field,
                    "a map {friction_multiplier, cornering_stiffness, rolling_resistance}")) {
      return;
    }
    MapFields map(reporter_, field);
    if (const auto multiplier = map.optional("friction_multiplier")) {
      change.friction_multiplier =
          read_wheel_quantities(*multiplier, WheelGroups::None, Dimension::Dimensionless, false);
    }
    if (const auto stiffness = map.optional("cornering_stiffness")) {
      change.cornering_stiffness = read_wheel_quantities(*stiffness, WheelGroups::Axles,
                                                         Dimension::CorneringStiffness, true);
    }
    if (const auto rolling =
            optional_quantity(map, "rolling_resistance", Dimension::Dimensionless)) {
      require(*rolling, rolling->value >= 0 && rolling->value < 1, "must be >= 0 and < 1");
      change.rolling_resistance = rolling->value;
    }
    map.finish();
  }

  // ---- vehicle extensions: steering, weight transfer, trailer (SMAC-87) -------------------

  void read_steering(const Field& field, SteeringSystem& steering) {
    if (!expect_map(field, "a map {mode, inertia, friction_torque, max_angle, pneumatic_trail}")) {
      return;
    }
    MapFields map(reporter_, field);
    if (const auto mode = map.required("mode")) {
      if (const auto text = read_text(*mode)) {
        if (*text == "off") {
          steering.mode = SteeringSystem::Mode::Off;
        } else if (*text == "free") {
          steering.mode = SteeringSystem::Mode::Free;
        } else if (*text == "after_table") {
          steering.mode = SteeringSystem::Mode::AfterTable;
        } else if (*text == "from_contact") {
          steering.mode = SteeringSystem::Mode::FromContact;
        } else {
          error(*mode,
                "unknown mode '" + *text + "'; expected off, free, after_table or from_contact");
        }
      }
    }
    read_positive(map, "inertia", Dimension::YawInertia, &steering.inertia);
    if (const auto friction = optional_quantity(map, "friction_torque", Dimension::Torque)) {
      require_non_negative(*friction, Dimension::Torque);
      steering.friction_torque = friction->value;
    }
    if (const auto max_angle = optional_quantity(map, "max_angle", Dimension::Angle)) {
      require(*max_angle, max_angle->value > 0 && max_angle->value < 90.0 * kDegToRad,
              "must be > 0 deg and < 90 deg");
      steering.max_angle = max_angle->value;
    }
    if (const auto trail = optional_quantity(map, "pneumatic_trail", Dimension::Length)) {
      require(*trail, trail->value >= 0 && trail->value < 0.3, "must be >= 0 m and < 0.3 m");
      steering.pneumatic_trail = trail->value;
    }
    map.finish();
  }

  // The block's presence enables the transfer unless it says `enabled: false`.
  void read_weight_transfer(const Field& field, WeightTransfer& transfer) {
    if (!expect_map(field, "a map {enabled, arm, frequency, damping_ratio}")) return;
    MapFields map(reporter_, field);
    transfer.enabled = true;
    if (const auto enabled = map.optional("enabled")) {
      transfer.enabled = read_bool(*enabled).value_or(true);
    }
    // Negative: the collision force acts above the CG (an underride), pitching the other way.
    if (const auto arm = optional_quantity(map, "arm", Dimension::Length)) {
      require(*arm, std::abs(arm->value) < 3.0, "must be > -3 m and < 3 m");
      transfer.arm = arm->value;
    }
    read_positive(map, "frequency", Dimension::Frequency, &transfer.frequency);
    if (const auto ratio = optional_quantity(map, "damping_ratio", Dimension::Dimensionless)) {
      require_non_negative(*ratio, Dimension::Dimensionless);
      transfer.damping_ratio = ratio->value;
    }
    map.finish();
  }

  // `geometry` is the towing vehicle's, already read: the hitch must lie on it.
  std::optional<Trailer> read_trailer(const Field& field, const Geometry& geometry) {
    if (!expect_map(field,
                    "a trailer {mass, yaw_inertia, geometry, hitch, tires, controls, "
                    "articulation, structure}")) {
      return std::nullopt;
    }
    MapFields map(reporter_, field);
    Trailer trailer;
    if (const auto description = map.optional("description")) {
      trailer.description = read_text(*description).value_or("");
    }
    if (const auto mass = required_quantity(map, "mass", Dimension::Mass)) {
      require_positive_within(*mass, limits::kMinMass, limits::kMaxMass, Dimension::Mass);
      trailer.mass = mass->value;
    }
    if (const auto inertia = required_quantity(map, "yaw_inertia", Dimension::YawInertia)) {
      require_positive_within(*inertia, limits::kMinYawInertia, limits::kMaxYawInertia,
                              Dimension::YawInertia);
      trailer.yaw_inertia = inertia->value;
    }
    std::optional<double> axle_x;
    if (const auto trailer_geometry = map.required("geometry")) {
      axle_x = read_trailer_geometry(*trailer_geometry, trailer);
    }
    if (const auto hitch = map.required("hitch")) read_hitch(*hitch, geometry, axle_x, trailer);
    if (const auto tires = map.optional("tires")) read_trailer_tires(*tires, trailer);
    if (const auto controls = map.optional("controls")) read_trailer_controls(*controls, trailer);
    if (const auto articulation = map.optional("articulation")) {
      read_articulation(*articulation, trailer);
    }
    if (const auto structure = map.optional("structure")) {
      trailer.structure = read_structure(*structure);
    }
    map.finish();
    return trailer;
  }

  // Returns the axle x when it was read (and is < 0), for the hitch's check.
  std::optional<double> read_trailer_geometry(const Field& field, Trailer& trailer) {
    if (!expect_map(field, "a map {length, width, cg_to_front, axle_x, track}")) {
      return std::nullopt;
    }
    constexpr Dimension kLength = Dimension::Length;
    MapFields map(reporter_, field);
    const auto length = required_quantity(map, "length", kLength);
    const auto width = required_quantity(map, "width", kLength);
    const auto cg_to_front = required_quantity(map, "cg_to_front", kLength);
    const auto axle_x = required_quantity(map, "axle_x", kLength);
    const auto track = required_quantity(map, "track", kLength);
    const bool length_ok = length && require_body_length(*length);
    if (width) require_body_length(*width);
    if (cg_to_front) {
      if (length_ok) {
        require(*cg_to_front, cg_to_front->value > 0 && cg_to_front->value < length->value,
                "must be > 0 m and < length (" + si_text(length->value, kLength) + ")");
      } else {
        require_positive(*cg_to_front, kLength);
      }
    }
    const bool axle_ok =
        axle_x && require(*axle_x, axle_x->value < 0, "must be < 0 m (behind the trailer CG)");
    if (track) require_body_length(*track);
    if (length) trailer.length = length->value;
    if (width) trailer.width = width->value;
    if (cg_to_front) trailer.cg_to_front = cg_to_front->value;
    if (axle_x) trailer.axle_x = axle_x->value;
    if (track) trailer.track = track->value;
    map.finish();
    if (!axle_ok) return std::nullopt;
    return axle_x->value;
  }

  void read_hitch(const Field& field, const Geometry& geometry, std::optional<double> axle_x,
                  Trailer& trailer) {
    if (!expect_map(field, "a map {x, trailer_x}")) return;
    constexpr Dimension kLength = Dimension::Length;
    MapFields map(reporter_, field);
    if (const auto x = required_quantity(map, "x", kLength)) {
      // Checked against the vehicle's outline only when its geometry was valid.
      if (geometry.length > 0 && geometry.cg_to_front > 0 &&
          geometry.cg_to_front < geometry.length) {
        const double rearmost = -geometry.cg_to_rear() - 2.0;
        require(*x, x->value > rearmost && x->value < geometry.cg_to_front,
                "must lie on the vehicle, at most 2 m behind its rear bumper: > " +
                    si_text(rearmost, kLength) + " and < cg_to_front (" +
                    si_text(geometry.cg_to_front, kLength) + ")");
      }
      trailer.tractor_hitch_x = x->value;
    }
    if (const auto trailer_x = required_quantity(map, "trailer_x", kLength)) {
      if (axle_x) {
        require(*trailer_x, trailer_x->value > 0 && trailer_x->value > *axle_x,
                "must be > 0 m and > axle_x (" + si_text(*axle_x, kLength) + ")");
      } else {
        require_positive(*trailer_x, kLength);
      }
      trailer.hitch_x = trailer_x->value;
    }
    map.finish();
  }

  // A trailer wheel quantity: one value for both wheels, or a map {LT, RT} or {all}.
  std::array<std::optional<double>, 2> read_trailer_wheel_quantities(const Field& field,
                                                                     Dimension dimension,
                                                                     bool strictly_positive) {
    if (field.node.IsMap()) {
      return read_wheel_quantities(field, WheelGroups::All, dimension, strictly_positive,
                                   kTrailerWheelNames);
    }
    if (!field.node.IsScalar()) {
      error(field, "expected one value for both wheels, or a map {all} or of wheels {" +
                       wheel_list(kTrailerWheelNames) + "}; got " + node_kind(field.node));
      return {};
    }
    const std::optional<double> value = read_wheel_quantity(field, dimension, strictly_positive);
    return {value, value};
  }

  void read_trailer_tires(const Field& field, Trailer& trailer) {
    if (!expect_map(field, "a map {cornering_stiffness, friction_multiplier}")) return;
    MapFields map(reporter_, field);
    if (const auto stiffness = map.optional("cornering_stiffness")) {
      trailer.cornering_stiffness =
          read_trailer_wheel_quantities(*stiffness, Dimension::CorneringStiffness, true);
    }
    if (const auto multiplier = map.optional("friction_multiplier")) {
      const auto values =
          read_trailer_wheel_quantities(*multiplier, Dimension::Dimensionless, false);
      for (std::size_t wheel = 0; wheel < values.size(); ++wheel) {
        if (values[wheel]) trailer.friction_multiplier[wheel] = *values[wheel];
      }
    }
    map.finish();
  }

  void read_trailer_controls(const Field& field, Trailer& trailer) {
    if (!expect_map(field, "a map {brake}")) return;
    MapFields map(reporter_, field);
    if (const auto brake = map.optional("brake")) {
      const auto tables = read_brake_tables(*brake, kTrailerWheelNames);
      for (std::size_t wheel = 0; wheel < tables.size(); ++wheel) {
        if (tables[wheel]) trailer.brake[wheel] = *tables[wheel];
      }
    }
    map.finish();
  }

  void read_articulation(const Field& field, Trailer& trailer) {
    if (!expect_map(field, "a map {friction, stops, stop_moment, jackknife}")) return;
    MapFields map(reporter_, field);
    if (const auto friction = optional_quantity(map, "friction", Dimension::Torque)) {
      require_non_negative(*friction, Dimension::Torque);
      trailer.articulation_friction = friction->value;
    }
    if (const auto stops = map.optional("stops")) {
      if (stops->node.IsSequence() && stops->node.size() == 2) {
        const auto start = read_quantity(element(*stops, 0), Dimension::Angle);
        const auto end = read_quantity(element(*stops, 1), Dimension::Angle);
        if (start) {
          require(*start, start->value > 0 && start->value < kPi, "must be > 0 deg and < 180 deg");
          trailer.stop_start = start->value;
        }
        if (end) {
          if (start) {
            require(*end, end->value > start->value && end->value <= kPi,
                    "must be > the start (" + si_text(start->value, Dimension::Angle) +
                        ") and <= 180 deg");
          } else {
            require(*end, end->value > 0 && end->value <= kPi, "must be > 0 deg and <= 180 deg");
          }
          trailer.stop_end = end->value;
        }
      } else {
        error(*stops,
              "expected [start, end] (angles where the stop moment begins and reaches "
              "stop_moment), got " +
                  node_kind(stops->node));
      }
    }
    if (const auto moment = optional_quantity(map, "stop_moment", Dimension::Torque)) {
      require_positive(*moment, Dimension::Torque);
      trailer.stop_moment = moment->value;
    }
    read_positive(map, "jackknife", Dimension::Angle, &trailer.jackknife_angle);
    map.finish();
  }

  // ---- start -----------------------------------------------------------------------------

  void read_start(const Field& field) {
    if (!expect_map(field, "a map of vehicle id to start state")) return;
    MapFields map(reporter_, field);
    for (std::size_t i = 0; i < scenario_.vehicles.size(); ++i) {
      const std::string& id = scenario_.vehicles[i].id;
      if (id.empty()) continue;
      if (const auto state = map.optional(id)) {
        read_start_state(*state, scenario_.vehicles[i], scenario_.start[i]);
        const StartState& start = scenario_.start[i];
        if (scenario_.vehicles[i].fixed && (start.speed != 0.0 || start.yaw_rate != 0.0)) {
          error(*state, "vehicle '" + id + "' is a fixed object: its speed and yaw_rate must be 0");
        }
      } else {
        reporter_.error(field.mark, join_path(field.path, id),
                        "no start state for vehicle '" + id + "'; every vehicle needs one");
      }
    }
    if (vehicles_listed_) map.finish("vehicle id");
  }

  void read_start_state(const Field& field, const Vehicle& vehicle, StartState& state) {
    if (!expect_map(field, "a map {x, y, heading, speed, sideslip, yaw_rate}")) return;
    MapFields map(reporter_, field);
    if (const auto x = optional_quantity(map, "x", Dimension::Length)) state.x = x->value;
    if (const auto y = optional_quantity(map, "y", Dimension::Length)) state.y = y->value;
    if (const auto heading = optional_quantity(map, "heading", Dimension::Angle)) {
      state.heading = heading->value;
    }
    if (const auto speed = optional_quantity(map, "speed", Dimension::Speed)) {
      require_non_negative(*speed, Dimension::Speed);
      state.speed = speed->value;
    }
    if (const auto sideslip = optional_quantity(map, "sideslip", Dimension::Angle)) {
      state.sideslip = sideslip->value;
    }
    if (const auto yaw_rate = optional_quantity(map, "yaw_rate", Dimension::AngularRate)) {
      state.yaw_rate = yaw_rate->value;
    }
    // Articulated vehicles: vehicle heading minus trailer heading, and its rate.
    const auto articulation = optional_quantity(map, "articulation", Dimension::Angle);
    const auto rate = optional_quantity(map, "articulation_rate", Dimension::AngularRate);
    for (const auto& quantity : {articulation, rate}) {
      if (quantity && !vehicle.trailer) {
        error(*quantity,
              "only for a vehicle with a trailer (vehicle '" + vehicle.id + "' has none)");
      }
    }
    if (articulation) state.articulation = articulation->value;
    if (rate) state.articulation_rate = rate->value;
    map.finish();
  }

  // ---- constraints -----------------------------------------------------------------------

  void read_constraints(const Field& field) {
    if (!expect_sequence(field, "a list of constraints")) return;
    if (!within_count(field, limits::kMaxConstraints, "constraints")) return;
    for (std::size_t i = 0; i < field.node.size(); ++i) read_constraint(element(field, i), i);
  }

  void read_constraint(const Field& field, std::size_t index) {
    if (!expect_map(field,
                    "a constraint {name, between, point, start, duration, linear, angular}")) {
      return;
    }
    MapFields map(reporter_, field);
    ImpulsiveConstraint constraint;
    constraint.name = "constraint " + std::to_string(index + 1);
    if (const auto name = map.optional("name")) {
      if (const auto text = read_text(*name)) constraint.name = *text;
    }
    bool between_ok = false;
    if (const auto between = map.required("between")) {
      between_ok = read_between(*between, constraint);
    }
    const auto point_field = map.required("point");
    const std::optional<Vec2> point = point_field ? read_point(*point_field) : std::nullopt;
    if (point) constraint.point = *point;
    if (const auto start = map.optional("start")) {
      // "contact" (the default) leaves the start to the first contact.
      if (!(start->node.IsScalar() && start->node.Scalar() == "contact")) {
        if (const auto time = read_quantity(*start, Dimension::Time)) {
          require_non_negative(*time, Dimension::Time);
          constraint.start = time->value;
        }
      }
    }
    if (const auto duration = required_quantity(map, "duration", Dimension::Time)) {
      require_positive(*duration, Dimension::Time);
      constraint.duration = duration->value;
    }
    const auto linear = map.optional("linear");
    const auto angular = map.optional("angular");
    if (!linear && !angular) error(field, "needs linear or angular (or both)");
    if (linear) {
      read_constraint_part(*linear,
                           {Dimension::ForcePerLength, Dimension::Damping, Dimension::Impulse},
                           &constraint.stiffness, &constraint.damping, &constraint.max_impulse);
    }
    if (angular) {
      read_constraint_part(
          *angular,
          {Dimension::RotationalStiffness, Dimension::RotationalDamping, Dimension::AngularImpulse},
          &constraint.angular_stiffness, &constraint.angular_damping,
          &constraint.max_angular_impulse);
    }
    map.finish();
    if (between_ok && point) scenario_.constraints.push_back(std::move(constraint));
  }

  // `between: [vehicle, vehicle]` or `[vehicle, ground]`; false when it is not usable.
  bool read_between(const Field& field, ImpulsiveConstraint& constraint) {
    if (!field.node.IsSequence() || field.node.size() != 2) {
      error(field,
            "expected [vehicle, vehicle] or [vehicle, ground], got " + node_kind(field.node));
      return false;
    }
    std::array<std::optional<int>, 2> indices;  // -1: ground
    for (std::size_t i = 0; i < 2; ++i) {
      const Field item = element(field, i);
      const auto id = read_text(item);
      if (!id) continue;
      if (*id == "ground") {
        if (i == 0) {
          error(item, "ground may only be the second: [vehicle, ground]");
        } else {
          indices[i] = -1;
        }
        continue;
      }
      const int vehicle = scenario_.vehicle_index(*id);
      if (vehicle < 0) {
        if (vehicles_listed_) {
          error(item, "no vehicle '" + *id + "' in vehicles" + defined_vehicles());
        }
        continue;
      }
      if (i == 1 && indices[0] == vehicle) {
        error(item, "the same vehicle '" + *id +
                        "' twice; a constraint joins two vehicles, or a vehicle and ground");
        continue;
      }
      indices[i] = vehicle;
    }
    if (!indices[0] || !indices[1]) return false;
    constraint.vehicle = *indices[0];
    constraint.other = *indices[1];
    return true;
  }

  struct PartDimensions {
    Dimension stiffness;
    Dimension damping;
    Dimension max_impulse;
  };

  // A linear or angular part {stiffness, damping, max_impulse}: a spring and/or damper (one of
  // them > 0) with a capacity.
  void read_constraint_part(const Field& field, const PartDimensions& dimensions, double* stiffness,
                            double* damping, double* max_impulse) {
    if (!expect_map(field, "a map {stiffness, damping, max_impulse}")) return;
    MapFields map(reporter_, field);
    const auto spring = optional_quantity(map, "stiffness", dimensions.stiffness);
    const auto damper = optional_quantity(map, "damping", dimensions.damping);
    if (spring) {
      require_non_negative(*spring, dimensions.stiffness);
      *stiffness = spring->value;
    }
    if (damper) {
      require_non_negative(*damper, dimensions.damping);
      *damping = damper->value;
    }
    // Both zero (given as 0 or left out); a value already reported is not reported again.
    const bool spring_zero = spring ? spring->value == 0 : !map.has("stiffness");
    const bool damper_zero = damper ? damper->value == 0 : !map.has("damping");
    if (spring_zero && damper_zero) error(field, "needs stiffness or damping (or both) > 0");
    if (const auto capacity = required_quantity(map, "max_impulse", dimensions.max_impulse)) {
      require_positive(*capacity, dimensions.max_impulse);
      *max_impulse = capacity->value;
    }
    map.finish();
  }

  // ---- simulation ------------------------------------------------------------------------

  void read_simulation(const Field& field) {
    if (!expect_map(field, "a map {max_time, dt, inter_vehicle_friction, ...}")) return;
    MapFields map(reporter_, field);
    SimulationSettings& settings = scenario_.simulation;
    read_positive(map, "max_time", Dimension::Time, &settings.max_time);
    if (const auto dt = map.optional("dt")) {
      if (expect_map(*dt, "a map {trajectory, collision, separation}")) {
        MapFields steps(reporter_, *dt);
        read_positive(steps, "trajectory", Dimension::Time, &settings.dt_trajectory);
        read_positive(steps, "collision", Dimension::Time, &settings.dt_collision);
        read_positive(steps, "separation", Dimension::Time, &settings.dt_separation);
        steps.finish();
      }
    }
    // >= 0: SimulationSettings::validate (validate_simulation), whose message is the same.
    if (const auto friction =
            optional_quantity(map, "inter_vehicle_friction", Dimension::Dimensionless)) {
      settings.inter_vehicle_friction = friction->value;
    }
    if (const auto band =
            optional_quantity(map, "inter_vehicle_friction_speed", Dimension::Speed)) {
      require_positive(*band, Dimension::Speed);
      settings.inter_vehicle_friction_speed = band->value;
    }
    if (const auto spacing = optional_quantity(map, "vector_spacing", Dimension::Angle)) {
      const double count = 2.0 * kPi / spacing->value;
      require(*spacing,
              spacing->value >= 0.1 * kDegToRad && spacing->value <= 5.0 * kDegToRad &&
                  std::abs(count - std::round(count)) < 1e-6,
              "must be between 0.1 and 5 deg and divide 360 deg into a whole number of vectors");
      settings.vector_spacing = spacing->value;
    }
    if (const auto window = optional_quantity(map, "separation_window", Dimension::Time)) {
      require_non_negative(*window, Dimension::Time);
      settings.separation_window = window->value;
    }
    if (const auto rest = map.optional("rest")) {
      if (expect_map(*rest, "a map {speed, yaw_rate}")) {
        MapFields thresholds(reporter_, *rest);
        read_positive(thresholds, "speed", Dimension::Speed, &settings.rest_speed);
        read_positive(thresholds, "yaw_rate", Dimension::AngularRate, &settings.rest_yaw_rate);
        thresholds.finish();
      }
    }
    map.finish();
  }

  // The rules of the simulation settings (SimulationSettings::validate, core/rules.cpp) have
  // the last word on them, for every command: each problem is located at its field (or, for a
  // field the file leaves at its default, at the simulation block or the file's start), unless
  // the field already has a problem of its own from above. The rest of the model's rules are
  // the commands' that simulate (tools/case/case_rules.h).
  void validate_simulation() {
    for (Problem& problem : scenario_.simulation.validate()) {
      problem.field = "simulation." + problem.field;
      if (reporter_.has_reported(problem.field)) continue;
      reporter_.add(case_file_.diagnostic(problem.field, std::move(problem.message)));
    }
  }

  // ---- evidence --------------------------------------------------------------------------

  void read_evidence(const Field& field) {
    if (!expect_map(field,
                    "a map {rest, positions, marks, crush, departure, delta_v, speed, edr}")) {
      return;
    }
    MapFields map(reporter_, field);
    Evidence& evidence = scenario_.evidence;
    for_each_item(map, "rest", [&](const Field& item) { read_rest(item, evidence.rest); });
    for_each_item(map, "positions",
                  [&](const Field& item) { read_rest(item, evidence.positions); });
    for_each_item(map, "marks", [&](const Field& item) { read_mark(item); });
    for_each_item(map, "crush", [&](const Field& item) { read_crush(item); });
    for_each_item(map, "departure", [&](const Field& item) { read_departure(item); });
    for_each_item(map, "delta_v", [&](const Field& item) { read_scalar(item, evidence.delta_v); });
    for_each_item(map, "speed", [&](const Field& item) { read_scalar(item, evidence.speed); });
    for_each_item(map, "edr", [&](const Field& item) { read_edr(item); });
    map.finish();
  }

  // An event data recorder's download (evidence.edr; cases/case-format.md).
  void read_edr(const Field& field) {
    MapFields map(reporter_, field);
    EdrEvidence item;
    const auto vehicle = read_vehicle_reference(map);
    bool vehicle_ok = vehicle.has_value();
    if (vehicle) {
      const auto vehicle_field = map.optional("vehicle");
      if (scenario_.vehicles[*vehicle].fixed) {
        error(*vehicle_field, "vehicle '" + scenario_.vehicles[*vehicle].id +
                                  "' is a fixed object; it has no event data recorder");
        vehicle_ok = false;
      }
      for (const EdrEvidence& earlier : scenario_.evidence.edr) {
        if (earlier.vehicle == *vehicle) {
          error(*vehicle_field, "vehicle '" + scenario_.vehicles[*vehicle].id +
                                    "' already has an edr item; give one per vehicle");
          vehicle_ok = false;
        }
      }
    }
    if (const auto module = map.optional("module")) {
      if (const auto point = read_point(*module)) item.module = *point;
    }
    if (const auto window = map.optional("time_zero")) {
      if (expect_map(*window, "a map {min, max}")) {
        MapFields bounds(reporter_, *window);
        const auto low = optional_quantity(bounds, "min", Dimension::Time);
        const auto high = optional_quantity(bounds, "max", Dimension::Time);
        if (low) item.time_zero_min = low->value;
        if (high) item.time_zero_max = high->value;
        if (low && high) {
          require(*low, low->value <= high->value,
                  "must be <= max (" + si_text(high->value, Dimension::Time) + ")");
        } else if (low) {
          require(*low, low->value <= item.time_zero_max,
                  "must be <= the default max " + si_text(item.time_zero_max, Dimension::Time));
        } else if (high) {
          require(*high, high->value >= item.time_zero_min,
                  "must be >= the default min " + si_text(item.time_zero_min, Dimension::Time));
        }
        bounds.finish();
      }
    }
    bool has_record = false;
    if (const auto delta_v = map.optional("delta_v")) {
      if (expect_map(*delta_v, "a map {longitudinal, lateral, sigma}")) {
        MapFields channels(reporter_, *delta_v);
        const auto any = [](const Quantity&) {};
        if (const auto longitudinal = channels.required("longitudinal")) {
          item.longitudinal = read_table(*longitudinal, Dimension::Speed, any);
          if (longitudinal->node.IsSequence() && longitudinal->node.size() == 0) {
            error(*longitudinal, "needs at least 1 row [t, dv]");
          }
        }
        if (const auto lateral = channels.optional("lateral")) {
          item.lateral = read_table(*lateral, Dimension::Speed, any);
        }
        if (const auto sigma = channels.optional("sigma")) {
          if (expect_map(*sigma, "a map {fraction, floor}")) {
            MapFields sigmas(reporter_, *sigma);
            // 0 allowed: the pulse's +-10 % is carried by the recorder's gain.
            if (const auto fraction =
                    optional_quantity(sigmas, "fraction", Dimension::Dimensionless)) {
              require_non_negative(*fraction, Dimension::Dimensionless);
              item.delta_v_sigma_fraction = fraction->value;
            }
            read_positive(sigmas, "floor", Dimension::Speed, &item.delta_v_sigma_floor);
            sigmas.finish();
          }
        }
        channels.finish();
        has_record = true;
      }
    }
    if (const auto pre_crash = map.optional("pre_crash")) {
      read_pre_crash(*pre_crash, &item.pre_crash);
      has_record = true;
    }
    if (const auto sigma = map.optional("sigma")) {
      if (expect_map(*sigma, "a map {speed, speed_scale}")) {
        MapFields sigmas(reporter_, *sigma);
        read_positive(sigmas, "speed", Dimension::Speed, &item.speed_sigma);
        read_positive(sigmas, "speed_scale", Dimension::Dimensionless, &item.speed_scale_sd);
        sigmas.finish();
      }
    }
    if (!has_record) error(field, "needs delta_v or pre_crash (or both)");
    map.finish();
    if (!vehicle_ok || !has_record) return;
    item.vehicle = *vehicle;
    scenario_.evidence.edr.push_back(std::move(item));
  }

  // Service brake as an EDR report prints it: on/off (any case), or true/false.
  std::optional<bool> read_on_off(const Field& field) {
    if (field.node.IsScalar()) {
      std::string text = field.node.Scalar();
      std::transform(text.begin(), text.end(), text.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (text == "on" || text == "true") return true;
      if (text == "off" || text == "false") return false;
    }
    error(field, "expected on or off (or true, false), got " + node_kind(field.node));
    return std::nullopt;
  }

  // Pre-crash rows [t, speed, brake] with optional accelerator (fraction 0..1; null when not
  // recorded) and steering (steering-wheel angle) columns; t <= 0, not decreasing.
  void read_pre_crash(const Field& field, std::vector<EdrPreCrashSample>* samples) {
    if (!expect_sequence(field, "a list of rows [t, speed, brake, accelerator, steering]")) return;
    if (!within_count(field, limits::kMaxTableRows, "rows")) return;
    if (field.node.size() == 0) error(field, "needs at least 1 row [t, speed, brake]");
    std::optional<Quantity> previous_time;
    for (std::size_t i = 0; i < field.node.size(); ++i) {
      const Field row = element(field, i);
      if (!row.node.IsSequence() || row.node.size() < 3 || row.node.size() > 5) {
        error(row,
              "each row must be [t, speed, brake] with optional accelerator and steering, "
              "got " +
                  node_kind(row.node));
        continue;
      }
      EdrPreCrashSample sample;
      const auto time = read_quantity(element(row, 0), Dimension::Time);
      const auto speed = read_quantity(element(row, 1), Dimension::Speed);
      const auto brake = read_on_off(element(row, 2));
      bool ok = time && speed && brake;
      if (time && !require(*time, time->value <= 0.0, "must be <= 0 s (before time zero)")) {
        ok = false;
      }
      if (speed && !require_non_negative(*speed, Dimension::Speed)) ok = false;
      if (row.node.size() >= 4 && !row.node[3].IsNull()) {
        if (const auto accelerator = read_quantity(element(row, 3), Dimension::Dimensionless)) {
          if (require(*accelerator, accelerator->value >= 0.0 && accelerator->value <= 1.0,
                      "must be a fraction 0 .. 1 of full pedal")) {
            sample.accelerator = accelerator->value;
          }
        }
      }
      if (row.node.size() == 5 && !row.node[4].IsNull()) {
        if (const auto steering = read_quantity(element(row, 4), Dimension::Angle)) {
          sample.steering = steering->value;
        }
      }
      if (!ok) continue;
      if (previous_time && time->value < previous_time->value) {
        error(row, "times must not decrease: t = " + time->written +
                       " comes after t = " + previous_time->written);
      }
      previous_time = time;
      sample.time = time->value;
      sample.speed = speed->value;
      sample.brake = *brake;
      samples->push_back(sample);
    }
  }

  void for_each_item(MapFields& map, std::string_view key,
                     const std::function<void(const Field&)>& read_item) {
    const auto list = map.optional(key);
    if (!list || !expect_sequence(*list, "a list of evidence items")) return;
    if (!within_count(*list, limits::kMaxListEntries, "evidence items")) return;
    for (std::size_t i = 0; i < list->node.size(); ++i) {
      const Field item = element(*list, i);
      if (expect_map(item, "an evidence item {vehicle, ...}")) read_item(item);
    }
  }

  void read_rest(const Field& field, std::vector<RestEvidence>& items) {
    MapFields map(reporter_, field);
    RestEvidence item;
    const auto vehicle = read_vehicle_reference(map);
    const auto x = required_quantity(map, "x", Dimension::Length);
    const auto y = required_quantity(map, "y", Dimension::Length);
    if (const auto heading = optional_quantity(map, "heading", Dimension::Angle)) {
      item.heading = heading->value;
    }
    // The item may be the vehicle's trailer (smacfit).
    if (const auto trailer = map.optional("trailer")) {
      if (const auto value = read_bool(*trailer)) {
        item.trailer = *value;
        if (item.trailer && vehicle && !scenario_.vehicles[*vehicle].trailer) {
          error(*trailer, "vehicle " + scenario_.vehicles[*vehicle].id + " has no trailer");
        }
      }
    }
    if (const auto sigma = map.optional("sigma")) {
      if (expect_map(*sigma, "a map {position, heading}")) {
        MapFields sigmas(reporter_, *sigma);
        read_positive(sigmas, "position", Dimension::Length, &item.sigma_position);
        read_positive(sigmas, "heading", Dimension::Angle, &item.sigma_heading);
        sigmas.finish();
      }
    }
    map.finish();
    if (!vehicle || !x || !y) return;
    item.vehicle = *vehicle;
    item.position = Vec2(x->value, y->value);
    items.push_back(item);
  }

  void read_mark(const Field& field) {
    MapFields map(reporter_, field);
    MarkEvidence item;
    const auto vehicle = read_vehicle_reference(map);
    bool wheel_ok = false;
    if (const auto wheel = map.required("wheel")) {
      if (const auto name = read_text(*wheel)) {
        if (*name == "CG") {
          item.wheel = -1;
          wheel_ok = true;
        } else if (const auto index = wheel_index(*name)) {
          item.wheel = *index;
          wheel_ok = true;
        } else if (*name == "LT" || *name == "RT") {
          // A trailer's wheel: only for a vehicle with a trailer.
          if (vehicle && !scenario_.vehicles[*vehicle].trailer) {
            error(*wheel, "wheel '" + *name + "' is a trailer's; vehicle " +
                              scenario_.vehicles[*vehicle].id + " has no trailer");
          } else {
            item.wheel = *name == "LT" ? kTrailerWheelLT : kTrailerWheelRT;
            wheel_ok = true;
          }
        } else {
          error(*wheel, "unknown wheel '" + *name + "'; expected LF, RF, LR, RR, LT, RT or CG");
        }
      }
    }
    if (const auto points = map.required("points")) {
      item.points = read_points(*points);
      if (points->node.IsSequence() && points->node.size() == 0) {
        error(*points, "needs at least 1 point");
      }
    }
    read_positive(map, "sigma", Dimension::Length, &item.sigma);
    map.finish();
    if (!vehicle || !wheel_ok) return;
    item.vehicle = *vehicle;
    scenario_.evidence.marks.push_back(std::move(item));
  }

  void read_crush(const Field& field) {
    MapFields map(reporter_, field);
    CrushEvidence item;
    const auto vehicle = read_vehicle_reference(map);
    bool side_ok = false;
    if (const auto side = map.required("side")) {
      if (const auto name = read_text(*side)) {
        if (const auto parsed = side_from_name(*name)) {
          item.side = *parsed;
          side_ok = true;
        } else {
          error(*side, "unknown side '" + *name + "'; expected front, rear, left or right");
        }
      }
    }
    if (const auto width = required_quantity(map, "width", Dimension::Length)) {
      require_positive_within(*width, limits::kMinBodyLength, limits::kMaxCrushWidth,
                              Dimension::Length);
      item.width = width->value;
    }
    if (const auto offset = optional_quantity(map, "offset", Dimension::Length)) {
      item.offset = offset->value;
    }
    std::optional<std::size_t> depth_count;
    if (const auto depths = map.required("depths")) {
      if (expect_sequence(*depths, "a list of crush depths [C1, ..., Cn]") &&
          within_count(*depths, limits::kMaxListEntries, "depths")) {
        depth_count = depths->node.size();
        for (std::size_t i = 0; i < depths->node.size(); ++i) {
          if (const auto depth = read_quantity(element(*depths, i), Dimension::Length)) {
            if (require_non_negative(*depth, Dimension::Length)) {
              require(*depth, depth->value <= limits::kMaxCrushDepth,
                      "must be <= " + si_text(limits::kMaxCrushDepth, Dimension::Length));
            }
            item.depths.push_back(depth->value);
          }
        }
        if (*depth_count < 2) {
          error(*depths, "needs at least 2 depths (C1..Cn), got " + std::to_string(*depth_count));
        }
      }
    }
    if (const auto c1_end = map.optional("c1_end")) {
      if (const auto name = read_text(*c1_end)) {
        const auto parsed = crush_end_from_name(*name);
        const std::string side_name(kSideNames[static_cast<std::size_t>(item.side)]);
        const bool across = item.side == Side::Front || item.side == Side::Rear;
        const std::string expected = !side_ok ? "left, right, rear or front"
                                     : across ? "left or right for a " + side_name + " profile"
                                              : "rear or front for a " + side_name + " profile";
        if (!parsed) {
          error(*c1_end, "unknown end '" + *name + "'; expected " + expected);
        } else if (side_ok && !is_end_of(item.side, *parsed)) {
          error(*c1_end,
                "'" + *name + "' is not an end of the " + side_name + "; expected " + expected);
        } else {
          item.c1_end = *parsed;
        }
      }
    }
    if (const auto pdof = optional_quantity(map, "pdof", Dimension::Angle)) item.pdof = pdof->value;
    if (const auto stiffness = map.optional("stiffness")) {
      if (expect_sequence(*stiffness, "a list of zone stiffnesses [{A, B}, ...]") &&
          within_count(*stiffness, limits::kMaxListEntries, "zone stiffnesses")) {
        for (std::size_t i = 0; i < stiffness->node.size(); ++i) {
          if (const auto zone = read_crash3_stiffness(element(*stiffness, i))) {
            item.zone_stiffness.push_back(*zone);
          }
        }
        const std::size_t count = stiffness->node.size();
        if (depth_count && *depth_count >= 2 && count != *depth_count - 1) {
          error(*stiffness, "needs " + std::to_string(*depth_count - 1) +
                                " entries (one per zone between the " +
                                std::to_string(*depth_count) + " depths), got " +
                                std::to_string(count));
        }
      }
    }
    read_positive(map, "sigma", Dimension::Length, &item.sigma);
    map.finish();
    if (!vehicle || !side_ok) return;
    item.vehicle = *vehicle;
    scenario_.evidence.crush.push_back(std::move(item));
  }

  void read_departure(const Field& field) {
    MapFields map(reporter_, field);
    DepartureEvidence item;
    const auto vehicle = read_vehicle_reference(map);
    const auto direction = required_quantity(map, "direction", Dimension::Angle);
    if (const auto speed = optional_quantity(map, "speed", Dimension::Speed)) {
      require_non_negative(*speed, Dimension::Speed);
      item.speed = speed->value;
    }
    if (const auto yaw_rate = optional_quantity(map, "yaw_rate", Dimension::AngularRate)) {
      item.yaw_rate = yaw_rate->value;
    }
    if (const auto sigma = map.optional("sigma")) {
      if (expect_map(*sigma, "a map {direction, speed, yaw_rate}")) {
        MapFields sigmas(reporter_, *sigma);
        read_positive(sigmas, "direction", Dimension::Angle, &item.sigma_direction);
        read_positive(sigmas, "speed", Dimension::Speed, &item.sigma_speed);
        read_positive(sigmas, "yaw_rate", Dimension::AngularRate, &item.sigma_yaw_rate);
        sigmas.finish();
      }
    }
    map.finish();
    if (!vehicle || !direction) return;
    item.vehicle = *vehicle;
    item.direction = direction->value;
    scenario_.evidence.departure.push_back(item);
  }

  void read_scalar(const Field& field, std::vector<ScalarEvidence>& items) {
    MapFields map(reporter_, field);
    ScalarEvidence item;
    const auto vehicle = read_vehicle_reference(map);
    const auto value = required_quantity(map, "value", Dimension::Speed);
    if (value) require_non_negative(*value, Dimension::Speed);
    read_positive(map, "sigma", Dimension::Speed, &item.sigma);
    map.finish();
    if (!vehicle || !value) return;
    item.vehicle = *vehicle;
    item.value = value->value;
    items.push_back(item);
  }

  // ---- fit -------------------------------------------------------------------------------

  // fit.uncertain (project extension): inputs Monte Carlo draws uniformly from [min, max].
  void read_uncertain(const Field& item) {
    if (!expect_map(item, "an uncertain input {name, min, max}")) return;
    MapFields map(reporter_, item);
    UncertainInput input;
    const auto name_field = map.required("name");
    Dimension dimension = Dimension::Dimensionless;
    bool name_ok = false;
    if (name_field) {
      if (const auto name = read_text(*name_field)) {
        input.name = *name;
        name_ok = true;
        const std::size_t dot = name->rfind('.');
        if (*name == "surface.friction") {
          input.kind = UnknownKind::SurfaceFriction;
        } else if (*name == "inter_vehicle_friction") {
          input.kind = UnknownKind::InterVehicleFriction;
        } else if (dot != std::string::npos && name->substr(dot + 1) == "stiffness") {
          input.kind = UnknownKind::StiffnessScale;
          input.vehicle = scenario_.vehicle_index(name->substr(0, dot));
          if (input.vehicle < 0 && vehicles_listed_) {
            error(*name_field, "no vehicle '" + name->substr(0, dot) + "' in the case");
            name_ok = false;
          }
        } else {
          error(*name_field, "unknown uncertain input '" + *name +
                                 "'; expected surface.friction, inter_vehicle_friction or "
                                 "<vehicle>.stiffness (a factor on its Kv, A and B)");
          name_ok = false;
        }
      }
    }
    const auto min = required_quantity(map, "min", dimension);
    const auto max = required_quantity(map, "max", dimension);
    if (min && max) {
      require(*max, max->value > min->value, "must be > min (" + min->written + ")");
      require_non_negative(*min, dimension);
      input.min = min->value;
      input.max = max->value;
    }
    map.finish();
    if (name_ok && min && max) fit_.uncertain.push_back(input);
  }

  void read_fit(const Field& field) {
    if (!expect_map(field,
                    "a map {unknowns, optimizer, starts, random_seed, uncertain, "
                    "model_uncertainty, max_wall_seconds, max_evaluations, posterior}"))
      return;
    MapFields map(reporter_, field);
    if (const auto unknowns = map.optional("unknowns")) {
      if (expect_sequence(*unknowns, "a list of unknowns [{name, min, max, within}, ...]") &&
          within_count(*unknowns, limits::kMaxListEntries, "unknowns")) {
        std::map<std::string, std::string> seen;  // name -> path of its first entry
        for (std::size_t i = 0; i < unknowns->node.size(); ++i) {
          const Field item = element(*unknowns, i);
          if (!expect_map(item, "an unknown {name, min, max, within, prior}")) continue;
          if (auto unknown = read_unknown(item, seen)) fit_.unknowns.push_back(std::move(*unknown));
        }
      }
    }
    if (const auto optimizer = map.optional("optimizer")) {
      if (const auto name = read_text(*optimizer)) {
        const std::vector<std::string> known = known_optimizers();
        if (std::find(known.begin(), known.end(), *name) == known.end()) {
          std::string list;
          for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
          error(*optimizer, "unknown optimizer '" + *name + "'; expected one of " + list);
        } else {
          fit_.optimizer = *name;
        }
      }
    }
    if (const auto starts = map.optional("starts")) {
      if (const auto count = read_integer(*starts)) {
        if (*count < 1) {
          error(*starts, "must be >= 1, got " + starts->node.Scalar());
        } else if (*count > limits::kMaxStarts) {
          error(*starts, "must be at most " + std::to_string(limits::kMaxStarts) +
                             " (each start is a local search), got " + starts->node.Scalar());
        } else {
          fit_.starts = static_cast<int>(*count);
        }
      }
    }
    if (const auto uncertain = map.optional("uncertain")) {
      if (expect_sequence(*uncertain, "a list of uncertain inputs [{name, min, max}, ...]") &&
          within_count(*uncertain, limits::kMaxListEntries, "uncertain inputs")) {
        for (std::size_t i = 0; i < uncertain->node.size(); ++i)
          read_uncertain(element(*uncertain, i));
      }
    }
    if (const auto seed = map.optional("random_seed")) {
      if (const auto value = read_integer(*seed)) {
        if (*value < 0) {
          error(*seed, "must be >= 0, got " + seed->node.Scalar());
        } else {
          fit_.random_seed = static_cast<std::uint64_t>(*value);
        }
      }
    }
    if (const auto model = map.optional("model_uncertainty")) read_model_uncertainty(*model);
    read_run_guards(map);
    if (const auto posterior = map.optional("posterior")) read_posterior(*posterior);
    map.finish();
  }

  // A whole number within [low, high] at `field`, or nullopt (reported).
  std::optional<std::int64_t> read_count(const Field& field, std::int64_t low, std::int64_t high) {
    const auto count = read_integer(field);
    if (!count) return std::nullopt;
    if (*count < low || *count > high) {
      error(field, "must be between " + std::to_string(low) + " and " + std::to_string(high) +
                       ", got " + std::to_string(*count));
      return std::nullopt;
    }
    return count;
  }

  // fit.posterior (project extension, fit/fit.md "Posterior sampling"): {samples, walkers, seed}.
  void read_posterior(const Field& field) {
    if (!expect_map(field, "a map {samples, walkers, seed}")) return;
    MapFields map(reporter_, field);
    if (const auto samples = map.required("samples")) {
      if (const auto count = read_count(*samples, 1, limits::kMaxPosteriorSamples)) {
        fit_.posterior.samples = static_cast<int>(*count);
      }
    }
    if (const auto walkers = map.optional("walkers")) {
      if (const auto count = read_count(*walkers, 2, 10000)) {
        fit_.posterior.walkers = static_cast<int>(*count);
      }
    }
    if (const auto seed = map.optional("seed")) {
      if (const auto value = read_count(*seed, 0, std::numeric_limits<std::int64_t>::max())) {
        fit_.posterior.seed = static_cast<std::uint64_t>(*value);
      }
    }
    map.finish();
  }

  // fit.max_wall_seconds and fit.max_evaluations (project extension): guards on the run, not
  // settings of its result (fit/fit.md, "Limits of a run").
  void read_run_guards(MapFields& map) {
    if (const auto wall = optional_quantity(map, "max_wall_seconds", Dimension::Time)) {
      if (require_positive_within(*wall, 1e-3, limits::kMaxFitWallSeconds, Dimension::Time)) {
        fit_.max_wall_seconds = wall->value;
      }
    }
    if (const auto evaluations = map.optional("max_evaluations")) {
      if (const auto count = read_integer(*evaluations)) {
        if (*count < 1 || *count > limits::kMaxFitEvaluations) {
          error(*evaluations, "must be between 1 and " +
                                  std::to_string(limits::kMaxFitEvaluations) + ", got " +
                                  std::to_string(*count));
        } else {
          fit_.max_evaluations = static_cast<long>(*count);
        }
      }
    }
  }

  // fit.model_uncertainty (project extension, fit/fit.md): the default nuisance parameters
  // and the crush model error.
  void read_model_uncertainty(const Field& field) {
    if (!expect_map(field, "a map {nuisance, fixed, crush_offset, crush_shape, impulse}")) return;
    MapFields map(reporter_, field);
    ModelUncertaintySpec& spec = fit_.model_uncertainty;
    if (const auto nuisance = map.optional("nuisance")) {
      if (const auto text = read_text(*nuisance)) {
        if (*text == "auto" || *text == "none") {
          spec.automatic = *text == "auto";
        } else {
          error(*nuisance, "expected auto or none, got '" + *text + "'");
        }
      }
    }
    if (const auto fixed = map.optional("fixed")) {
      if (expect_sequence(*fixed, "a list of nuisance parameter names") &&
          within_count(*fixed, limits::kMaxListEntries, "names")) {
        for (std::size_t i = 0; i < fixed->node.size(); ++i) {
          const Field item = element(*fixed, i);
          const auto name = read_text(item);
          if (!name) continue;
          std::string vehicle_id;
          const auto kind = parse_unknown_name(*name, &vehicle_id);
          if (!kind || !(is_model_input(*kind) || is_edr_nuisance(*kind))) {
            error(item, "'" + *name +
                            "' is not a nuisance parameter; expected <vehicle>.stiffness, "
                            "restitution, inter_vehicle_friction, surface.friction, "
                            "<vehicle>.edr_time_zero, .edr_scale, .edr_speed_scale or "
                            ".braking_deceleration");
          } else if (!vehicle_id.empty() && vehicles_listed_ &&
                     scenario_.vehicle_index(vehicle_id) < 0) {
            error(item, "no vehicle '" + vehicle_id + "' in vehicles" + defined_vehicles());
          } else {
            spec.fixed.push_back(*name);
          }
        }
      }
    }
    if (const auto offset = optional_quantity(map, "crush_offset", Dimension::Length)) {
      if (require_non_negative(*offset, Dimension::Length)) spec.crush_offset_sd = offset->value;
    }
    if (const auto shape = optional_quantity(map, "crush_shape", Dimension::Dimensionless)) {
      if (require_non_negative(*shape, Dimension::Dimensionless)) {
        spec.crush_shape_fraction = shape->value;
      }
    }
    if (const auto impulse = optional_quantity(map, "impulse", Dimension::Dimensionless)) {
      if (require_non_negative(*impulse, Dimension::Dimensionless)) {
        spec.impulse_fraction = impulse->value;
      }
    }
    map.finish();
  }

  // An unknown's prior {mean, sd} (project extension): mean in the unknown's units (default the
  // case's own value; for a factor the median, default 1), sd > 0 (for a factor, of ln).
  std::optional<PriorSpec> read_prior(const Field& field, UnknownKind kind) {
    if (!expect_map(field, "a prior {mean, sd}")) return std::nullopt;
    MapFields map(reporter_, field);
    const Dimension dimension = unknown_dimension(kind);
    PriorSpec prior;
    // A mean written but not readable (out of range, no number) is its own problem, reported
    // where it is; the prior is then not read further, so that no later rule calls it missing.
    const bool mean_written = map.has("mean");
    const auto mean = optional_quantity(map, "mean", dimension);
    const auto sd = required_quantity(map, "sd", dimension);
    bool ok = sd.has_value() && (mean.has_value() || !mean_written);
    if (mean) {
      prior.mean = mean->value;
      if (is_factor(kind)) ok = require_positive(*mean, dimension) && ok;
    }
    if (sd) {
      ok = require_positive(*sd, dimension) && ok;
      prior.sd = sd->value;
    }
    map.finish();
    if (!ok) return std::nullopt;
    return prior;
  }

  std::optional<UnknownSpec> read_unknown(const Field& field,
                                          std::map<std::string, std::string>& seen) {
    MapFields map(reporter_, field);
    UnknownSpec unknown;
    std::optional<UnknownKind> kind;
    bool vehicle_ok = true;
    if (const auto name_field = map.required("name")) {
      if (const auto name = read_text(*name_field)) {
        unknown.name = *name;
        std::string vehicle_id;
        kind = parse_unknown_name(*name, &vehicle_id);
        if (!kind) {
          error(*name_field,
                "unknown fit parameter '" + *name + "'; expected " + unknown_names_text());
        } else if (!vehicle_id.empty()) {
          unknown.vehicle = scenario_.vehicle_index(vehicle_id);
          const bool articulation =
              kind == UnknownKind::Articulation || kind == UnknownKind::ArticulationRate;
          if (unknown.vehicle >= 0 && articulation &&
              !scenario_.vehicles[unknown.vehicle].trailer) {
            error(*name_field,
                  "'" + *name + "' needs a vehicle with a trailer; " + vehicle_id + " has none");
          }
          if (unknown.vehicle >= 0 && kind == UnknownKind::StiffnessScale &&
              !scenario_.vehicles[unknown.vehicle].structure) {
            error(*name_field,
                  "'" + *name + "' needs a vehicle with a structure; " + vehicle_id + " has none");
          }
          if (unknown.vehicle >= 0 && is_edr_nuisance(*kind) &&
              std::none_of(
                  scenario_.evidence.edr.begin(), scenario_.evidence.edr.end(),
                  [&](const EdrEvidence& edr) { return edr.vehicle == unknown.vehicle; })) {
            error(*name_field, "'" + *name + "' needs an evidence.edr item of " + vehicle_id);
          }
          if (unknown.vehicle < 0) {
            vehicle_ok = false;
            if (vehicles_listed_) {
              error(*name_field,
                    "no vehicle '" + vehicle_id + "' in vehicles" + defined_vehicles());
            }
          }
        }
        if (kind) {
          const auto [earlier, inserted] = seen.emplace(*name, field.path);
          if (!inserted) error(*name_field, "already listed as " + earlier->second);
        }
      }
    }
    if (!kind) {
      // Without a kind the units of the bounds are unknown; claim the keys, read nothing.
      map.optional("min");
      map.optional("max");
      map.optional("within");
      map.optional("prior");
      map.finish();
      return std::nullopt;
    }
    unknown.kind = *kind;
    const Dimension dimension = unknown_dimension(*kind);
    const auto min = optional_quantity(map, "min", dimension);
    const auto max = optional_quantity(map, "max", dimension);
    const auto within = optional_quantity(map, "within", dimension);
    if (min) unknown.min = min->value;
    if (max) unknown.max = max->value;
    if (min && max) {
      require(*min, min->value <= max->value,
              "must be <= max (" + si_text(max->value, dimension) + ")");
    }
    if (within) {
      require_positive(*within, dimension);
      unknown.within = within->value;
    }
    if (const auto prior = map.optional("prior")) {
      unknown.prior = read_prior(*prior, *kind);
      if (unknown.prior && *kind == UnknownKind::Speed && !unknown.prior->mean) {
        error(*prior,
              "a prior on a speed needs its mean: the start speed is the search's first guess, "
              "not a measurement (a measured speed is evidence.speed)");
      }
    }
    map.finish();
    if (!vehicle_ok) return std::nullopt;
    return unknown;
  }

  Reporter& reporter_;
  const CaseFile& case_file_;  // for the locations of the fields
  Scenario& scenario_;
  FitSpec& fit_;
  bool vehicles_listed_ = false;  // the vehicles section was a list: references can be checked
};

}  // namespace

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
  return diagnostic;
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
  if (document && reporter.count() == before) {
    result.case_file.document = document;
    const DocumentNode root = document->root();
    if (root.IsNull()) {
      reporter.error(start_mark, "",
                     "the case is empty; expected a map with format, name, vehicles and start");
    } else {
      result.case_file.has_fit_section = root.IsMap() && root.find("fit").IsDefined();
      if (root.IsMap()) result.case_file.units = unit_system_named(root.find("units").Scalar());
      CaseParser parser(reporter, result.case_file);
      parser.read_root(Field{root, "", mark_of(root, start_mark)});
      // The stiffness matched once, from the evidence as read (core/structure.h).
      resolve_matching_depths(&result.case_file.scenario);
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

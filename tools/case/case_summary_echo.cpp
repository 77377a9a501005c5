// How the summary of a case writes a value: the members of Echo (tools/case/case_summary_parts.h).
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/units.h"
#include "tools/case/case_document.h"
#include "tools/case/case_summary_parts.h"

namespace smacfit::case_summary {

namespace {

// An unknown's bound as read: in its display unit (deg for angles, as si_to_display gives it).
std::string bound_text(Dimension dimension, double value_si) {
  const std::string_view unit = display_unit(dimension);
  return number(si_to_display(dimension, value_si)) + (unit.empty() ? "" : " ") + std::string(unit);
}

}  // namespace

std::optional<std::string> Echo::written(const std::string& field, Dimension dimension) const {
  if (!document_ || field.empty()) return std::nullopt;
  const DocumentNode node = document_->find(field);
  if (!node.IsScalar()) return std::nullopt;
  const std::string text = node.Scalar();
  const std::size_t begin = text.find_first_not_of(' ');
  if (begin == std::string::npos) return std::nullopt;
  const std::string trimmed = text.substr(begin, text.find_last_not_of(' ') - begin + 1);
  const std::size_t unit_at = trimmed.find_first_not_of("+-0123456789.eE");
  if (unit_at == std::string::npos || unit_at == 0) return std::nullopt;  // a plain number
  const std::size_t unit_begin = trimmed.find_first_not_of(' ', unit_at);
  const std::string unit = unit_begin == std::string::npos ? "" : trimmed.substr(unit_begin);
  if (unit.empty() || unit_factor(dimension, unit) == 1.0) return std::nullopt;  // SI as written
  return trimmed;
}

std::string Echo::shown(double si, Dimension dimension, const ShownUnit& unit,
                        const std::string& field, const std::string& as_read) const {
  if (const std::optional<std::string> text = written(field, dimension)) {
    return *text + " [" + as_read + "]";
  }
  if (unit.name == display_unit(dimension)) return as_read;
  return number(si * unit.per_si) + " " + std::string(unit.name) + " [" + as_read + "]";
}

std::string Echo::coordinates(const std::vector<Vec2>& list,
                              const std::vector<std::pair<std::string, std::string>>& fields,
                              const std::string& separator) const {
  const ShownUnit unit = shown_unit(Dimension::Length, units_);
  const std::string si_unit(display_unit(Dimension::Length));
  const auto coordinate = [&](double si, const std::string& field) {
    const std::optional<std::string> text = written(field, Dimension::Length);
    return text ? *text : number(si) + " " + si_unit;
  };
  std::string as_read;
  std::string as_written;
  std::string in_unit;
  bool any_written = false;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& [x_field, y_field] = fields[i];
    any_written = any_written || written(x_field, Dimension::Length).has_value() ||
                  written(y_field, Dimension::Length).has_value();
    const std::string next = i == 0 ? "(" : separator + "(";
    as_read += next + number(list[i].x()) + ", " + number(list[i].y()) + ")";
    as_written +=
        next + coordinate(list[i].x(), x_field) + ", " + coordinate(list[i].y(), y_field) + ")";
    in_unit +=
        next + number(list[i].x() * unit.per_si) + ", " + number(list[i].y() * unit.per_si) + ")";
  }
  const std::string read = as_read + " " + si_unit;
  if (any_written) return as_written + " [" + read + "]";
  if (unit.name == si_unit) return read;
  return in_unit + " " + std::string(unit.name) + " [" + read + "]";
}

std::string Echo::points(const std::vector<Vec2>& list, const std::string& field,
                         const std::string& separator) const {
  std::vector<std::pair<std::string, std::string>> fields;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = field.empty() ? "" : field + "[" + std::to_string(i) + "]";
    fields.emplace_back(at.empty() ? "" : at + "[0]", at.empty() ? "" : at + "[1]");
  }
  return coordinates(list, fields, separator);
}

std::string Echo::bound(double si, Dimension dimension, const std::string& field) const {
  return shown(si, dimension, shown_unit(dimension, units_), field, bound_text(dimension, si));
}

std::string Echo::depths(const std::vector<double>& list, const std::string& field) const {
  const ShownUnit unit = shown_crush_unit(units_);
  const std::string si_unit(display_unit(Dimension::Length));
  std::string as_read;
  std::string as_written;
  std::string in_unit;
  bool any_written = false;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string next = i == 0 ? "" : ", ";
    const std::optional<std::string> text =
        written(field + "[" + std::to_string(i) + "]", Dimension::Length);
    any_written = any_written || text.has_value();
    as_read += next + number(list[i]);
    as_written += next + (text ? *text : number(list[i]) + " " + si_unit);
    in_unit += next + number(list[i] * unit.per_si);
  }
  const std::string read = as_read + " " + si_unit;
  if (any_written) return as_written + " [" + read + "]";
  if (unit.name == si_unit) return read;
  return in_unit + " " + std::string(unit.name) + " [" + read + "]";
}

}  // namespace smacfit::case_summary

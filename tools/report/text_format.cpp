#include "tools/report/text_format.h"

#include <cmath>

namespace smacfit {

std::string fixed(double value, int decimals) { return fixed_text(value, decimals); }

std::string markdown_table_head(const std::vector<std::string>& columns) {
  std::string header = "|";
  std::string separator = "|";
  for (const std::string& column : columns) {
    header += " " + column + " |";
    separator += "---|";
  }
  return header + "\n" + separator + "\n";
}

double nice_step(double raw) {
  if (!(raw > 0)) return 1.0;
  const double exponent = std::floor(std::log10(raw));
  const double base = std::pow(10.0, exponent);
  const double f = raw / base;
  const double n = f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0;
  return n * base;
}

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

double in_unit(double value_si, Dimension dimension, std::string_view unit) {
  return value_si / unit_factor(dimension, unit).value_or(1.0);
}

}  // namespace smacfit

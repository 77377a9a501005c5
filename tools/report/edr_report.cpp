#include "tools/report/edr_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "fit/edr.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

// Value and sd of the unknown of `kind` for `vehicle` (null without the unknown).
nlohmann::json fitted(const ParameterSet& parameters, const FitSummary& summary, UnknownKind kind,
                      int vehicle, double unit = 1.0) {
  const int index = parameters.find(kind, vehicle);
  if (index < 0 || summary.values.empty()) return nullptr;
  const std::size_t i = static_cast<std::size_t>(index);
  nlohmann::json out = {{"name", parameters.unknowns[i].name},
                        {"value", summary.values[i] * unit},
                        {"min", parameters.unknowns[i].lower * unit},
                        {"max", parameters.unknowns[i].upper * unit}};
  out["sd"] = summary.sd ? nlohmann::json((*summary.sd)[i] * unit) : nlohmann::json(nullptr);
  return out;
}

// The rows of one EDR block at the best fit: {t, recorded, simulated, sigma}.
nlohmann::json series(const FitSummary& summary, const std::string& evidence) {
  for (const ResidualBlock& block : summary.best.blocks) {
    if (block.evidence != evidence) continue;
    return {{"t", block.times},
            {"recorded", block.measured},
            {"simulated", block.simulated},
            {"sigma", block.sigma}};
  }
  return nullptr;
}

struct Series {
  std::vector<double> t, recorded, simulated, sigma;
};

std::vector<double> numbers(const nlohmann::json& j, const char* key) {
  std::vector<double> out;
  if (!j.is_object() || !j.contains(key) || !j[key].is_array()) return out;
  for (const auto& v : j[key]) out.push_back(v.is_number() ? v.get<double>() : 0.0);
  return out;
}

Series read_series(const nlohmann::json& j) {
  Series s;
  s.t = numbers(j, "t");
  s.recorded = numbers(j, "recorded");
  s.simulated = numbers(j, "simulated");
  s.sigma = numbers(j, "sigma");
  const std::size_t n =
      std::min({s.t.size(), s.recorded.size(), s.simulated.size(), s.sigma.size()});
  s.t.resize(n);
  s.recorded.resize(n);
  s.simulated.resize(n);
  s.sigma.resize(n);
  return s;
}

// A plot of recorded (points with +-1 sigma bars) against simulated (line) series, in the
// display unit `scale` (e.g. 3.6 for km/h); `flags` marks points drawn hollow (hard braking).
std::string plot_svg(const std::string& title, const std::string& unit, double scale,
                     const std::vector<std::pair<std::string, Series>>& curves,
                     const std::vector<double>& flagged_times) {
  constexpr double kWidth = 520, kHeight = 260, kLeft = 56, kRight = 12, kTop = 52, kBottom = 40;
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
  double y_lo = 0.0, y_hi = 0.0;
  for (const auto& [name, s] : curves) {
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      t_lo = std::min(t_lo, s.t[k]);
      t_hi = std::max(t_hi, s.t[k]);
      for (double y : {s.recorded[k] - s.sigma[k], s.recorded[k] + s.sigma[k], s.simulated[k]}) {
        y_lo = std::min(y_lo, y * scale);
        y_hi = std::max(y_hi, y * scale);
      }
    }
  }
  if (!(t_hi > t_lo)) {
    t_lo = std::isfinite(t_lo) ? t_lo - 1.0 : 0.0;
    t_hi = t_lo + 2.0;
  }
  if (!(y_hi > y_lo)) y_hi = y_lo + 1.0;
  // Ticks at round values: about four steps on each axis, the value range widened to whole steps.
  const double t_step = nice_step((t_hi - t_lo) / 5.0);
  const double y_step = nice_step((y_hi - y_lo) / 4.0);
  y_lo = std::floor(y_lo / y_step) * y_step;
  y_hi = std::ceil(y_hi / y_step) * y_step;
  const int t_decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(t_step) - 1e-9)));
  const int y_decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(y_step) - 1e-9)));
  const auto px = [&](double t) {
    return kLeft + (t - t_lo) / (t_hi - t_lo) * (kWidth - kLeft - kRight);
  };
  const auto py = [&](double y) {
    return kHeight - kBottom - (y * scale - y_lo) / (y_hi - y_lo) * (kHeight - kTop - kBottom);
  };
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"edr-plot\" viewBox=\"0 0 " << kWidth
      << " " << kHeight << "\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" role=\"img\" aria-label=\"" << xml_escape(title) << "\">\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" fill=\"#fff\"/>\n"
      << "<text x=\"" << kLeft << "\" y=\"16\" font-size=\"13\">" << xml_escape(title)
      << "</text>\n";
  // Grid lines and labels at the round ticks within the range.
  out << "<g stroke=\"#999\" stroke-width=\"1\" font-size=\"10\" fill=\"#333\">\n";
  // A tick value by its index, exactly 0 at the origin (no "-0" label).
  const auto tick = [](long index, double step) {
    return index == 0 ? 0.0 : static_cast<double>(index) * step;
  };
  const long t_first = std::lround(std::ceil(t_lo / t_step - 1e-9));
  const long t_last = std::lround(std::floor(t_hi / t_step + 1e-9));
  for (long i = t_first; i <= t_last; ++i) {
    const double t = tick(i, t_step);
    const double x_px = px(t);
    out << "<line x1=\"" << fixed(x_px, 1) << "\" y1=\"" << kHeight - kBottom << "\" x2=\""
        << fixed(x_px, 1) << "\" y2=\"" << kTop << "\" stroke=\"#eee\"/>"
        << "<text x=\"" << fixed(x_px, 1) << "\" y=\"" << kHeight - kBottom + 14
        << "\" text-anchor=\"middle\" stroke=\"none\">" << fixed(t, t_decimals) << "</text>\n";
  }
  const long y_first = std::lround(y_lo / y_step);
  const long y_last = std::lround(y_hi / y_step);
  for (long i = y_first; i <= y_last; ++i) {
    const double y = tick(i, y_step);
    const double y_px = kHeight - kBottom - (y - y_lo) / (y_hi - y_lo) * (kHeight - kTop - kBottom);
    out << "<line x1=\"" << kLeft << "\" y1=\"" << fixed(y_px, 1) << "\" x2=\"" << kWidth - kRight
        << "\" y2=\"" << fixed(y_px, 1) << "\" stroke=\"#eee\"/>"
        << "<text x=\"" << kLeft - 4 << "\" y=\"" << fixed(y_px + 3, 1)
        << "\" text-anchor=\"end\" stroke=\"none\">" << fixed(y, y_decimals) << "</text>\n";
  }
  out << "<text x=\"" << (kLeft + kWidth - kRight) / 2 << "\" y=\"" << kHeight - 6
      << "\" text-anchor=\"middle\" stroke=\"none\">recorder time (s)</text>\n"
      << "<text x=\"12\" y=\"" << (kTop + kHeight - kBottom) / 2
      << "\" text-anchor=\"middle\" stroke=\"none\" transform=\"rotate(-90 12 "
      << (kTop + kHeight - kBottom) / 2 << ")\">" << xml_escape(unit) << "</text>\n</g>\n";
  const char* colours[] = {"#1f5fa8", "#c0392b"};
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Series& s = curves[c].second;
    const char* colour = colours[c % 2];
    out << "<polyline class=\"simulated\" fill=\"none\" stroke=\"" << colour
        << "\" stroke-width=\"1.8\" points=\"";
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      out << fixed(px(s.t[k]), 1) << "," << fixed(py(s.simulated[k]), 1) << " ";
    }
    out << "\"/>\n<g class=\"recorded\" stroke=\"" << colour << "\">\n";
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      const bool hollow = std::any_of(flagged_times.begin(), flagged_times.end(),
                                      [&](double t) { return std::abs(t - s.t[k]) < 1e-9; });
      out << "<line x1=\"" << fixed(px(s.t[k]), 1) << "\" y1=\""
          << fixed(py(s.recorded[k] - s.sigma[k]), 1) << "\" x2=\"" << fixed(px(s.t[k]), 1)
          << "\" y2=\"" << fixed(py(s.recorded[k] + s.sigma[k]), 1) << "\"/>"
          << "<circle cx=\"" << fixed(px(s.t[k]), 1) << "\" cy=\"" << fixed(py(s.recorded[k]), 1)
          << "\" r=\"3\" fill=\"" << (hollow ? "#fff" : colour) << "\"/>\n";
    }
    out << "</g>\n<text x=\"" << kWidth - kRight << "\" y=\"" << 30 + 13 * static_cast<double>(c)
        << "\" font-size=\"11\" text-anchor=\"end\" fill=\"" << colour << "\">"
        << xml_escape(curves[c].first) << ": points recorded (+-1 sigma), line simulated</text>\n";
  }
  out << "</svg>\n";
  return out.str();
}

std::string value_text(const nlohmann::json& j, double unit, int decimals,
                       const std::string& suffix) {
  if (!j.is_object() || !j.contains("value") || !j["value"].is_number()) return "not fitted";
  std::string text = fixed(j["value"].get<double>() * unit, decimals);
  if (j.contains("sd") && j["sd"].is_number()) {
    text += " &#177; " + fixed(j["sd"].get<double>() * unit, decimals);
  }
  return suffix.empty() ? text : text + " " + suffix;
}

}  // namespace

nlohmann::json edr_json(const Scenario& scenario, const ParameterSet& parameters,
                        const FitSummary& summary) {
  nlohmann::json out = nlohmann::json::array();
  for (const EdrEvidence& edr : scenario.evidence.edr) {
    const std::string& id = scenario.vehicles[static_cast<std::size_t>(edr.vehicle)].id;
    nlohmann::json hard = nlohmann::json::array();
    const std::vector<bool> flags = hard_braking_samples(edr.pre_crash);
    for (std::size_t k = 0; k < flags.size(); ++k) {
      if (flags[k]) hard.push_back(edr.pre_crash[k].time);
    }
    nlohmann::json entry = {
        {"vehicle", id},
        {"module", {{"x", edr.module.x()}, {"y", edr.module.y()}}},
        {"time_zero", fitted(parameters, summary, UnknownKind::EdrTimeZero, edr.vehicle)},
        {"pulse_scale", fitted(parameters, summary, UnknownKind::EdrScale, edr.vehicle)},
        {"speed_scale", fitted(parameters, summary, UnknownKind::EdrSpeedScale, edr.vehicle)},
        // In m/s^2 (the unknown itself is in g).
        {"braking_deceleration",
         fitted(parameters, summary, UnknownKind::BrakingDeceleration, edr.vehicle, kGravity)},
        {"hard_braking_times", hard},
        {"longitudinal", series(summary, "edr " + id + " longitudinal delta-V")},
        {"lateral", series(summary, "edr " + id + " lateral delta-V")},
        {"pre_crash", series(summary, "edr " + id + " pre-crash speed")},
    };
    out.push_back(entry);
  }
  return out;
}

std::string edr_section_html(const nlohmann::json& result) {
  if (!result.is_object() || !result.contains("edr") || !result["edr"].is_array() ||
      result["edr"].empty()) {
    return "";
  }
  std::ostringstream out;
  out << "<section id=\"edr\">\n<h2>Event data recorder</h2>\n";
  for (const nlohmann::json& edr : result["edr"]) {
    const std::string id = edr.value("vehicle", std::string("?"));
    out << "<h3>" << xml_escape(id) << "</h3>\n<p class=\"key\">Fitted: recorder time zero "
        << value_text(edr["time_zero"], 1000.0, 1, "ms after first contact") << "; pulse gain "
        << value_text(edr["pulse_scale"], 1.0, 3, "") << "; pre-crash speed calibration "
        << value_text(edr["speed_scale"], 1.0, 3, "") << "; braking deceleration before contact "
        << value_text(edr["braking_deceleration"], 1.0, 2, "m/s&#178;");
    if (edr["braking_deceleration"].is_object() && edr["braking_deceleration"].contains("value")) {
      out << " (" << value_text(edr["braking_deceleration"], 1.0 / kGravity, 2, "g") << ")";
    }
    out << ".";
    const std::vector<double> hard = numbers(edr, "hard_braking_times");
    if (!hard.empty()) {
      out << " <span class=\"warning\">Hard braking at";
      for (std::size_t k = 0; k < hard.size(); ++k)
        out << (k == 0 ? " " : ", ") << fixed(hard[k], 1);
      out << " s: the wheel-speed based speeds may under-read (wheel lock, ABS); their sigma is "
             "widened (hollow points).</span>";
    }
    out << "</p>\n<figure class=\"edr-figure\">\n";
    std::vector<std::pair<std::string, Series>> pulse;
    if (edr.contains("longitudinal") && edr["longitudinal"].is_object()) {
      pulse.emplace_back("longitudinal", read_series(edr["longitudinal"]));
    }
    if (edr.contains("lateral") && edr["lateral"].is_object()) {
      pulse.emplace_back("lateral", read_series(edr["lateral"]));
    }
    if (!pulse.empty()) {
      out << plot_svg(id + " delta-V pulse (vehicle axes)", "delta-V (km/h)", 3.6, pulse, {});
    }
    if (edr.contains("pre_crash") && edr["pre_crash"].is_object()) {
      out << plot_svg(id + " pre-crash speed", "speed (km/h)", 3.6,
                      {{"speed", read_series(edr["pre_crash"])}}, hard);
    }
    out << "</figure>\n";
  }
  out << "</section>\n";
  return out.str();
}

}  // namespace smacfit

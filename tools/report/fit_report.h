// The report of a fit: the Markdown report (also what `smacfit fit` prints) and the `--json`
// result object (SI; report data added by tools/report/report_data.h).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/crash3_case.h"
#include "fit/crash3_seed.h"
#include "fit/fitter.h"
#include "fit/parameters.h"
#include "fit/posterior.h"
#include "tools/case/case_reader.h"

namespace smacfit {

// What a fit's report is made of.
struct FitReportInput {
  const CaseFile& case_file;
  const ParameterSet& parameters;
  const FitSummary& summary;
  // The report's CRASH3 answer: `smacfit crash`'s analysis of the case (core/crash3_case.h,
  // restitution 0), the same method and numbers.
  const Crash3CaseAnalysis& crash3;
  // The CRASH3 start point of the search (fit/crash3_seed.h), named where it differs.
  const Crash3Seed& seed;
  const std::optional<MonteCarloSummary>& mc;
  const nlohmann::json& run;  // the run record
  const std::optional<PosteriorSummary>& posterior;
  // The system the Markdown report writes its quantities in (the JSON is SI).
  UnitSystem units = UnitSystem::Si;
};

// Above this p-value a fit is "suspiciously good": a chi-square that small happens by chance
// once in a thousand when the sigmas are right, so the sigmas are likely too wide (ours).
inline constexpr double kSuspiciouslyGoodP = 0.999;

// The verdict the reports give: fit_quality_name (fit/fitter.h), but "suspiciously good" for a
// good fit with p > kSuspiciouslyGoodP.
std::string fit_verdict(const FitSummary& summary);

// An unknown "set by its prior, not by the evidence": it has a prior, its sd is within 10 % of
// the prior's sd and its value within 0.1 prior sd of the prior's mean (a log-normal prior: in
// ln, the sd of ln taken as sd / value). `value` and `sd` in SI.
bool set_by_prior(const Unknown& unknown, double value, double sd);

// The Markdown report: verdict, headline intervals, unknowns, residuals, CRASH3, Monte Carlo and
// posterior sections, warnings, the run record.
std::string markdown_report(const FitReportInput& input);

// The `--json` result object (without report data and the posterior).
nlohmann::json fit_json(const FitReportInput& input);

}  // namespace smacfit

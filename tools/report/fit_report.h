// The report of a fit: the Markdown report (also what `smacfit fit` prints) and the `--json`
// result object (SI; report data added by tools/report/report_data.h).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "fit/crash3_seed.h"
#include "fit/fitter.h"
#include "fit/parameters.h"
#include "fit/posterior.h"
#include "tools/case/case_reader.h"

namespace smacfit {

// The Markdown report: verdict, headline intervals, unknowns, residuals, CRASH3, Monte Carlo and
// posterior sections, warnings, the run record `run`.
std::string markdown_report(const CaseFile& case_file, const ParameterSet& parameters,
                            const FitSummary& summary, const Crash3Seed& crash3,
                            const std::optional<MonteCarloSummary>& mc, const nlohmann::json& run,
                            const std::optional<PosteriorSummary>& posterior);

// The `--json` result object (without report data).
nlohmann::json fit_json(const CaseFile& case_file, const ParameterSet& parameters,
                        const FitSummary& summary, const Crash3Seed& crash3,
                        const std::optional<MonteCarloSummary>& mc, const nlohmann::json& run);

}  // namespace smacfit

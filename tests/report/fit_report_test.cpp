// The fit report's verdicts and quantities, on their own: "suspiciously good" above p 0.999,
// "set by its prior" for an unknown the evidence leaves at its prior, each quantity at the
// precision its sigma supports and never "-0.00", the batch summary reading the new verdict.
#include "tools/report/fit_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fit/fitter.h"
#include "fit/parameters.h"
#include "tools/report/batch_summary.h"
#include "tools/report/quantity_text.h"
#include "tools/report/text_format.h"

namespace smacfit {
namespace {

FitSummary summary_with_p(double p) {
  FitSummary summary;
  summary.status = FitStatus::Converged;
  summary.degrees_of_freedom = 10;
  summary.p_value = p;
  return summary;
}

// p = 1.0000 at chi-square/dof 0.11 was called "good" (the EDR worked example): the sigmas are
// too wide, and the verdict says so.
TEST(FitVerdict, AFitTooGoodForItsSigmasIsSuspiciouslyGood) {
  EXPECT_EQ(fit_verdict(summary_with_p(1.0)), "suspiciously good");
  EXPECT_EQ(fit_verdict(summary_with_p(0.9995)), "suspiciously good");
  EXPECT_EQ(fit_verdict(summary_with_p(0.999)), "good");
  EXPECT_EQ(fit_verdict(summary_with_p(0.5)), "good");
  EXPECT_EQ(fit_verdict(summary_with_p(0.01)), "questionable");
  EXPECT_EQ(fit_verdict(summary_with_p(1e-5)), "poor");
  FitSummary unassessed = summary_with_p(1.0);
  unassessed.p_value.reset();
  EXPECT_EQ(fit_verdict(unassessed), "unassessed");
}

Unknown with_prior(double mean, double sd, bool log_normal) {
  Unknown u;
  u.name = "V1.braking_deceleration";
  u.kind = UnknownKind::BrakingDeceleration;
  u.prior = Prior{mean, sd, log_normal};
  return u;
}

TEST(SetByPrior, AnUnknownTheEvidenceLeavesAtItsPriorIsMarked) {
  const Unknown normal = with_prior(0.56, 0.08, false);
  EXPECT_TRUE(set_by_prior(normal, 0.56, 0.08));
  EXPECT_TRUE(set_by_prior(normal, 0.567, 0.0875));   // 0.09 prior sd off, sd 9 % wider
  EXPECT_FALSE(set_by_prior(normal, 0.57, 0.08));     // 0.125 prior sd off the mean
  EXPECT_FALSE(set_by_prior(normal, 0.56, 0.07));     // the evidence narrowed it by 12.5 %
  EXPECT_FALSE(set_by_prior(normal, 0.56, 0.0890));   // widened by 11 %
  const Unknown factor = with_prior(1.0, 0.3, true);  // log-normal: in ln
  EXPECT_TRUE(set_by_prior(factor, 1.02, 0.3 * 1.02));
  EXPECT_FALSE(set_by_prior(factor, 1.05, 0.3 * 1.05));  // ln 1.05 = 0.16 sd_ln off
  Unknown free = normal;
  free.prior.reset();
  EXPECT_FALSE(set_by_prior(free, 0.56, 0.08));
}

TEST(QuantityText, PrecisionFollowsTheSigmaAndZeroHasNoSign) {
  EXPECT_EQ(decimals_for(0.85), 2);
  EXPECT_EQ(decimals_for(0.047), 3);
  EXPECT_EQ(decimals_for(5.0), 1);
  EXPECT_EQ(decimals_for(17.0), 0);
  EXPECT_EQ(decimals_for(0.0), 3);
  EXPECT_EQ(fixed(-0.001, 2), "0.00");
  EXPECT_EQ(fixed(-0.004, 0), "0");
  EXPECT_EQ(fixed(-0.01, 2), "-0.01");
  EXPECT_EQ(trimmed(17.0), "17");
  EXPECT_EQ(trimmed(0.1500), "0.15");
  EXPECT_EQ(trimmed(-0.0000001), "0");
  Unknown time_zero;
  time_zero.kind = UnknownKind::EdrTimeZero;
  time_zero.dimension = Dimension::Time;
  EXPECT_EQ(unknown_unit(time_zero).name, "ms");
  EXPECT_EQ(unknown_unit(time_zero).scale, 1000.0);
  EXPECT_EQ(unknown_unit(with_prior(0.5, 0.1, false)).name, "g");
  ResidualBlock exchange;
  exchange.evidence = "departure impulse exchange";
  EXPECT_EQ(residual_unit(exchange, "impulse error x", ParameterSet{}).name, "N s");
  ResidualBlock edr;
  edr.evidence = "edr V1 longitudinal delta-V";
  EXPECT_EQ(residual_unit(edr, "t = +0.010 s", ParameterSet{}).name, "km/h");
}

// The batch summary reads the verdict it is given (before: "suspiciously good" was refused as
// not good, questionable, poor or unassessed).
TEST(BatchSummary, ReadsTheSuspiciouslyGoodVerdict) {
  const nlohmann::json result = {{"format", "smacfit-result/1"},
                                 {"command", "fit"},
                                 {"status", "converged"},
                                 {"quality", "suspiciously good"},
                                 {"cost", 7.9},
                                 {"degrees_of_freedom", 72},
                                 {"p_value", 1.0},
                                 {"run", {{"wall_seconds", 1.0}}},
                                 {"vehicles", nlohmann::json::array()},
                                 {"unknowns", nlohmann::json::array()},
                                 {"crash3", {{"vehicles", nlohmann::json::array()}}}};
  const ResultFields fields = read_result_fields(result);
  ASSERT_TRUE(fields.entry) << fields.problem;
  EXPECT_EQ(*fields.entry->quality, "suspiciously good");
}

}  // namespace
}  // namespace smacfit

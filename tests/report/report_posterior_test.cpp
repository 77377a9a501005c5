// The posterior's figures: the draws of a fit with a posterior in its report data, and the
// checks of `posterior_draws` in a saved result read as hostile input; in the executable of
// report_test.cpp.
#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "tests/report/report_test_checks.h"
#include "tests/report/report_test_support.h"
#include "tools/report/result_checks.h"

namespace smacfit::testing {
namespace {

using nlohmann::json;

// ---- the posterior's figures: the draws in the report data --------------------------------

std::string data_case(const std::string& name) {
  return std::string(SMACFIT_SOURCE_DIR) + "/tests/data/" + name;
}

// The rows of a --chain CSV after its header, as numbers.
std::vector<std::vector<double>> chain_rows(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

// Two impact speeds, 4100 samples asked of 16 walkers: 4112 kept, so every 3rd is drawn (1371,
// at most 2000), in the chain's order; the `posterior` summary keeps its fields; `report`
// redraws the page byte for byte from the saved result.
TEST_F(ReportTest, FitWithAPosteriorCarriesEveryKthDrawOfTheImpactSpeeds) {
  const int status =
      smacfit("fit " + data_case("two-cars-braking.yaml") + " --posterior 4100 --chain " +
              path("chain.csv") + " --json " + path("fit.json") + " --html " + path("fit.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = json::parse(read_file(path("fit.json")));
  ASSERT_TRUE(result.contains("posterior_draws")) << result.dump().substr(0, 2000);
  const json& draws = result["posterior_draws"];
  const long kept = result["posterior"]["samples"].get<long>();
  ASSERT_GT(kept, 2000);
  const long every = (kept + 1999) / 2000;
  EXPECT_EQ(draws["kept"].get<long>(), kept);
  EXPECT_EQ(draws["every"].get<long>(), every);
  const long count = (kept + every - 1) / every;
  EXPECT_EQ(draws["count"].get<long>(), count);
  EXPECT_LE(count, 2000);
  ASSERT_EQ(draws["unknowns"].size(), 2u);
  const std::vector<std::vector<double>> rows = chain_rows(read_file(path("chain.csv")));
  ASSERT_EQ(static_cast<long>(rows.size()), kept);
  for (std::size_t s = 0; s < 2; ++s) {
    const json& speed = draws["unknowns"][s];
    EXPECT_EQ(speed["name"], s == 0 ? "V1.speed" : "V2.speed");
    EXPECT_EQ(speed["unit"], "m/s");
    ASSERT_EQ(static_cast<long>(speed["values"].size()), count);
    for (long k = 0; k < count; ++k) {  // chain columns: step, walker, V1.speed, V2.speed
      ASSERT_NEAR(speed["values"][k].get<double>(), rows[k * every][2 + s], 0.5e-4 + 1e-9)
          << speed["name"] << " draw " << k;
    }
  }
  std::set<std::string> summary_keys;
  for (const auto& [key, value] : result["posterior"].items()) summary_keys.insert(key);
  EXPECT_EQ(summary_keys,
            (std::set<std::string>{"samples", "walkers", "steps", "burn_in", "acceptance",
                                   "evaluations", "converged", "until_converged", "message",
                                   "unknowns", "delta_v", "basins"}));
  EXPECT_EQ(json::parse(embedded_result(read_file(path("fit.html")))), result);
  ASSERT_EQ(smacfit("report " + path("fit.json") + " --html " + path("again.html")), 0) << err();
  EXPECT_EQ(read_file(path("again.html")), read_file(path("fit.html")));
}

// A short posterior of all its kept samples (every 1); none without --posterior.
TEST_F(ReportTest, ShortPosteriorDrawsAllItsSamplesAndAFitWithoutOneHasNoDraws) {
  const int status = smacfit("fit " + data_case("two-cars-braking.yaml") +
                             " --posterior 300 --json " + path("fit.json"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = json::parse(read_file(path("fit.json")));
  const json& draws = result["posterior_draws"];
  EXPECT_EQ(draws["every"], 1);
  EXPECT_EQ(draws["count"], result["posterior"]["samples"]);
  ASSERT_EQ(smacfit("fit " + data_case("two-cars-braking.yaml") + " --json " + path("plain.json")),
            0)
      << err();
  EXPECT_FALSE(json::parse(read_file(path("plain.json"))).contains("posterior_draws"));
}

// `posterior_draws` of a saved result read as hostile input: lengths bounded, every value a
// number, each list as long as `count`, located by its JSON pointer.
json draws_result(const json& draws) {
  return {{"format", "smacfit-result/1"}, {"command", "fit"}, {"posterior_draws", draws}};
}
json good_draws() {
  return {{"every", 1},
          {"count", 3},
          {"kept", 3},
          {"unknowns",
           {{{"name", "V1.speed"}, {"unit", "m/s"}, {"values", {11.5, 11.7, 11.9}}},
            {{"name", "V2.speed"}, {"unit", "m/s"}, {"values", {8.5, 8.7, 8.9}}}}}};
}
std::string first_problem(const json& draws) {
  const std::vector<std::string> problems = result_problems(draws_result(draws), "r.json");
  return problems.empty() ? "" : problems.front();
}

TEST(PosteriorDrawsChecks, WellFormedDrawsPass) { EXPECT_EQ(first_problem(good_draws()), ""); }

TEST(PosteriorDrawsChecks, HostileDrawsAreRefusedWithTheirPointer) {
  json draws = good_draws();
  draws["count"] = 2001;
  EXPECT_EQ(first_problem(draws),
            "r.json: /posterior_draws/count: must be an integer within 0 .. 2000, got 2001");
  draws = good_draws();
  draws["count"] = 1.5;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/count: must be an integer"),
            std::string::npos);
  draws = good_draws();
  draws["unknowns"][1]["values"].erase(0);
  EXPECT_EQ(first_problem(draws),
            "r.json: /posterior_draws/unknowns/1/values: expected a list of the 3 draws, got 2 "
            "values");
  draws = good_draws();
  draws["unknowns"][0]["values"][2] = "fast";
  EXPECT_EQ(first_problem(draws),
            "r.json: /posterior_draws/unknowns/0/values/2: expected a number, got \"fast\"");
  draws = good_draws();
  draws["unknowns"][0]["values"][1] = nullptr;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0/values/1: expected a number"),
            std::string::npos);
  draws = good_draws();
  draws["unknowns"][0].erase("unit");
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0: expected {name, unit, values}"),
            std::string::npos);
  draws = good_draws();
  for (int i = 0; i < 21; ++i) draws["unknowns"].push_back(good_draws()["unknowns"][0]);
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns: expected a list of at most 20"),
            std::string::npos);
  draws = good_draws();
  draws["every"] = 0;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/every: must be an integer >= 1"),
            std::string::npos);
  EXPECT_NE(first_problem(json::array({1, 2})).find("/posterior_draws: expected an object"),
            std::string::npos);
}

TEST(PosteriorDrawsChecks, ANonFiniteOrAbsurdDrawIsRefused) {
  // A JSON file cannot hold inf or nan; a number beyond 1e15 is what a hostile file can.
  json draws = good_draws();
  draws["unknowns"][0]["values"][0] = 1e300;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0/values/0"), std::string::npos);
  draws["unknowns"][0]["values"][0] = std::numeric_limits<double>::infinity();
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0/values/0"), std::string::npos);
}

}  // namespace
}  // namespace smacfit::testing

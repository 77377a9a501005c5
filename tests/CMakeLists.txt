include(GoogleTest)

# smacfit_test(<name> <sources...> [LABELS <label>...]): one GoogleTest executable registered
# with CTest; its tests carry the labels (ctest -L / -LE).
function(smacfit_test name)
  cmake_parse_arguments(PARSE_ARGV 1 TEST "" "" "LABELS")
  add_executable(${name} ${TEST_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE smacfit::cli GTest::gtest_main smacfit_warnings)
  target_compile_definitions(${name} PRIVATE
    SMACFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SMACFIT_BINARY="$<TARGET_FILE:smacfit>")
  # Test names carry the executable as a prefix, so `ctest -R units` selects units_test.
  if(TEST_LABELS)
    gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS "${TEST_LABELS}")
  else()
    gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

smacfit_test(units_test unit/units_test.cpp LABELS unit)
# The case reader, one file per block of the case (tests/support/case_reader_support.h shared).
smacfit_test(case_reader_test unit/case_reader_test.cpp unit/case_reader_syntax_test.cpp
             unit/case_reader_vehicles_test.cpp unit/case_reader_extensions_test.cpp
             unit/case_reader_road_test.cpp unit/case_reader_evidence_test.cpp
             unit/case_reader_fit_test.cpp unit/case_reader_rules_test.cpp LABELS unit)
smacfit_test(case_site_test unit/case_site_test.cpp LABELS unit)
# The model's rules as core/ splits them: the rest, a vehicle's, the evidence's
# (tests/support/rules_test_support.h).
smacfit_test(rules_test unit/rules_test.cpp unit/rules_vehicle_test.cpp unit/rules_evidence_test.cpp
             LABELS unit)
smacfit_test(warning_test unit/warning_test.cpp LABELS unit)
smacfit_test(tire_test unit/tire_test.cpp LABELS unit)
# Braking and friction, handling, the run itself (tests/support/trajectory_test_support.h).
smacfit_test(trajectory_test physics/trajectory_test.cpp physics/trajectory_handling_test.cpp
             physics/trajectory_run_test.cpp LABELS physics)
# The damage analysis, the speeds, the RICSAC tests (tests/support/crash3_test_support.h).
smacfit_test(crash3_test unit/crash3_test.cpp unit/crash3_momentum_test.cpp
             unit/crash3_ricsac_test.cpp LABELS unit)
smacfit_test(cli_test cli/cli_test.cpp LABELS cli)
add_dependencies(cli_test smacfit)
smacfit_test(trajectory_analysis_test unit/trajectory_analysis_test.cpp LABELS unit)
smacfit_test(crash_cli_test cli/crash_cli_test.cpp LABELS cli)
add_dependencies(crash_cli_test smacfit)
smacfit_test(units_cli_test cli/units_cli_test.cpp LABELS cli)
add_dependencies(units_cli_test smacfit)
# "did you mean 12 in?": a number written without a unit among values that carry one.
smacfit_test(unit_hints_test cli/unit_hints_test.cpp LABELS cli)
add_dependencies(unit_hints_test smacfit)
# The progress line of a long run on a terminal, the stages a fit reports, silence off one.
smacfit_test(progress_test cli/progress_test.cpp LABELS cli)
add_dependencies(progress_test smacfit)
# Conservation laws, the contact itself, the run (tests/support/collision_test_support.h).
smacfit_test(collision_test physics/collision_test.cpp physics/collision_contact_test.cpp
             physics/collision_run_test.cpp LABELS physics)
smacfit_test(broad_phase_test physics/broad_phase_test.cpp LABELS physics)
# Oblique impacts: the contact's tangential impulse against planar impact mechanics.
smacfit_test(oblique_impact_test physics/oblique_impact_test.cpp LABELS physics)
smacfit_test(extensions_test physics/extensions_test.cpp LABELS physics)
# Free steering, impulsive constraints and weight transfer (tests/support/smac87_test_support.h).
smacfit_test(extensions_steer_test physics/extensions_steer_test.cpp
             physics/extensions_constraint_test.cpp physics/extensions_weight_transfer_test.cpp
             LABELS physics)
smacfit_test(fit_test fit/fit_test.cpp LABELS fit)
smacfit_test(nuisance_test fit/nuisance_test.cpp LABELS fit)
smacfit_test(edr_test fit/edr_test.cpp LABELS fit)
smacfit_test(model_reuse_test fit/model_reuse_test.cpp LABELS fit)
smacfit_test(ensemble_sampler_test fit/ensemble_sampler_test.cpp LABELS fit)
# The calibration study of the error bars: 88 synthetic fits in 10 families, the longest test.
# Registered by name, not discovered: the properties of discovered tests cannot hold a list, so
# the second label (long, which `ctest -LE long` leaves out) would be lost.
add_executable(calibration_test fit/calibration_test.cpp)
target_link_libraries(calibration_test PRIVATE smacfit::cli GTest::gtest_main smacfit_warnings)
target_compile_definitions(calibration_test PRIVATE SMACFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME calibration_test.FitCalibration.ErrorBarsCoverTheTruthOnSyntheticCasesTheFitDoesNotShare
         COMMAND calibration_test)
set_tests_properties(
  calibration_test.FitCalibration.ErrorBarsCoverTheTruthOnSyntheticCasesTheFitDoesNotShare
  PROPERTIES LABELS "fit;long"
             # Started first (ctest -j2 schedules by cost): the rest of the suite runs beside it.
             COST 100000)
# The same study with a posterior sampled until converged after every fit (fit/fit.md,
# "Calibration"): about an hour and a half on 2 threads, so not in the suite (tools/test.sh
# leaves the label `study` out); run by hand with `ctest --test-dir build -L study -V`.
add_test(NAME calibration_study.FitCalibration.PosteriorIntervalsCoverTheTruthInEveryFamily
         COMMAND calibration_test --gtest_filter=FitCalibration.PosteriorIntervals*)
set_tests_properties(
  calibration_study.FitCalibration.PosteriorIntervalsCoverTheTruthInEveryFamily
  PROPERTIES LABELS "fit;long;study" ENVIRONMENT "SMACFIT_CALIBRATION_POSTERIOR=auto")

# Scene diagrams and HTML reports: the SVG parsed with expat, the screenshots read with libpng;
# the browser test drives headless Chromium (tests/report/browser_test.cpp).
find_package(EXPAT REQUIRED)
find_package(PNG REQUIRED)
# A run's diagram and report, an articulated run's outputs, the posterior's draws
# (tests/report/report_test_checks.h).
smacfit_test(report_test report/report_test.cpp report/report_articulated_test.cpp
             report/report_posterior_test.cpp LABELS report)
target_link_libraries(report_test PRIVATE EXPAT::EXPAT)
add_dependencies(report_test smacfit)
smacfit_test(fit_report_test report/fit_report_test.cpp LABELS report)
# Labels that never overlap: every bundled case's diagram and plots (tools/report/label_placement.h).
smacfit_test(label_test report/label_test.cpp LABELS report)
target_link_libraries(label_test PRIVATE EXPAT::EXPAT)
add_dependencies(label_test smacfit)
# The road geometry of a case (`site`) in the diagram and the report page.
smacfit_test(site_svg_test report/site_svg_test.cpp LABELS report)
target_link_libraries(site_svg_test PRIVATE EXPAT::EXPAT)
add_dependencies(site_svg_test smacfit)
smacfit_test(report_browser_test report/browser_test.cpp LABELS report)
target_link_libraries(report_browser_test PRIVATE EXPAT::EXPAT PNG::PNG)
target_compile_definitions(report_browser_test PRIVATE
  SMACFIT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/report-images")
add_dependencies(report_browser_test smacfit)
smacfit_test(fit_cli_test cli/fit_cli_test.cpp LABELS cli)
add_dependencies(fit_cli_test smacfit)
smacfit_test(extensions_cli_test cli/extensions_cli_test.cpp LABELS cli)
add_dependencies(extensions_cli_test smacfit)
smacfit_test(robustness_cli_test cli/robustness_cli_test.cpp LABELS cli)
add_dependencies(robustness_cli_test smacfit)
smacfit_test(evidence_cli_test cli/evidence_cli_test.cpp LABELS cli)
add_dependencies(evidence_cli_test smacfit)
smacfit_test(outputs_cli_test cli/outputs_cli_test.cpp LABELS cli)
add_dependencies(outputs_cli_test smacfit)
smacfit_test(robustness_test unit/robustness_test.cpp LABELS unit)
# The golden regression tier: every bundled case's simulate, crash and fit results against
# tests/golden/ (tools/scripts/regenerate_golden.sh rewrites them).
smacfit_test(golden_test cli/golden_test.cpp LABELS golden)
add_dependencies(golden_test smacfit)
smacfit_test(batch_cli_test cli/batch_cli_test.cpp LABELS cli)
add_dependencies(batch_cli_test smacfit)
# check, simulate, fit, crash and batch give the same located problems for one broken case.
smacfit_test(same_problems_test cli/same_problems_test.cpp LABELS cli)
add_dependencies(same_problems_test smacfit)

# impulse_ratio: a contact's impulse in the struck side's frame beside planar impact mechanics
# (tests/physics/impulse_ratio_tool.cpp; fit/fit.md, "Oblique side impacts"). Not a test.
add_executable(impulse_ratio physics/impulse_ratio_tool.cpp)
target_link_libraries(impulse_ratio PRIVATE smacfit::cli smacfit_warnings)
target_include_directories(impulse_ratio PRIVATE ${PROJECT_SOURCE_DIR})

# Speed is measured here, not in timed tests. Run: build/bench/smacfit_bench
add_executable(smacfit_bench engine_bench.cpp)
target_link_libraries(smacfit_bench PRIVATE smacfit::core benchmark::benchmark smacfit_warnings)
target_include_directories(smacfit_bench PRIVATE ${PROJECT_SOURCE_DIR})
add_executable(crash3_bench crash3_bench.cpp)
target_link_libraries(crash3_bench PRIVATE smacfit::cli benchmark::benchmark smacfit_warnings)
target_include_directories(crash3_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(crash3_bench PRIVATE SMACFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Two-vehicle collision to rest. Run: build/bench/smacfit_collision_bench
add_executable(smacfit_collision_bench collision_bench.cpp)
target_link_libraries(smacfit_collision_bench PRIVATE smacfit::core benchmark::benchmark smacfit_warnings)
target_include_directories(smacfit_collision_bench PRIVATE ${PROJECT_SOURCE_DIR})
# The automatic fit of RICSAC 1 (2 and 6 unknowns, 2 threads). Run: build/bench/fit_bench
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE smacfit::cli benchmark::benchmark smacfit_warnings)
target_include_directories(fit_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fit_bench PRIVATE SMACFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Articulated vehicles: exact hitch vs the seed's spring coupling. Run: build/bench/articulated_bench
add_executable(articulated_bench articulated_bench.cpp)
target_link_libraries(articulated_bench PRIVATE smacfit::core benchmark::benchmark smacfit_warnings)
target_include_directories(articulated_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Cost per simulated second of a long run-out (the engine alone and with the report data) and
# per vehicle-second as vehicles are added. Run: build/bench/scaling_bench
add_executable(scaling_bench scaling_bench.cpp)
target_link_libraries(scaling_bench PRIVATE smacfit::cli benchmark::benchmark smacfit_warnings)
target_include_directories(scaling_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(scaling_bench PRIVATE SMACFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The cost of reading a case: time per MiB and heap bytes per byte of text, for cases growing
# to the 16 MiB limit. Run: build/bench/case_reader_bench
add_executable(case_reader_bench case_reader_bench.cpp)
target_link_libraries(case_reader_bench PRIVATE smacfit::cli benchmark::benchmark smacfit_warnings)
target_include_directories(case_reader_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(case_reader_bench PRIVATE SMACFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The posterior sampler: one step of 32 walkers on a cheap density, and its diagnostics.
# Run: build/bench/sampler_bench
add_executable(sampler_bench sampler_bench.cpp)
target_link_libraries(sampler_bench PRIVATE smacfit::fit benchmark::benchmark smacfit_warnings)
target_include_directories(sampler_bench PRIVATE ${PROJECT_SOURCE_DIR})

# The bench-smoke tier (ctest -L bench-smoke): every benchmark binary run briefly by
# bench_smoke.cmake, to show that it still runs and that its times and counters are sane; the
# figures are not compared with anything. fit_bench runs only its single evaluation: each of its
# whole fits takes seconds.
if(SMACFIT_BUILD_TESTS)
  function(bench_smoke target)
    cmake_parse_arguments(PARSE_ARGV 1 SMOKE "" "FILTER" "")
    add_test(NAME bench_smoke.${target}
             COMMAND ${CMAKE_COMMAND} -DBENCHMARK=$<TARGET_FILE:${target}>
                     -DFILTER=${SMOKE_FILTER} -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.cmake)
    set_tests_properties(bench_smoke.${target} PROPERTIES LABELS bench-smoke TIMEOUT 120)
  endfunction()
  bench_smoke(smacfit_bench)
  bench_smoke(smacfit_collision_bench)
  bench_smoke(articulated_bench)
  bench_smoke(crash3_bench)
  bench_smoke(fit_bench FILTER BM_EvaluateRicsac1)
  bench_smoke(scaling_bench)
  bench_smoke(case_reader_bench FILTER "BM_ReadBundledCase|/16$")
  bench_smoke(sampler_bench)
endif()

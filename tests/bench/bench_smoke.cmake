# One test of the bench-smoke tier (tests/bench/CMakeLists.txt): runs a Google Benchmark binary
# briefly and checks that it still runs and that what it reports is sane. Not a measurement.
#
#   cmake -DBENCHMARK=<binary> [-DFILTER=<regex>] -P bench_smoke.cmake
#
# Passes when the binary exits 0 and its JSON report holds at least one benchmark, none with an
# error, each with at least one iteration, positive real and CPU times and every counter a
# number >= 0. (A NaN or an infinity is not valid JSON, so it fails the parse.)
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED BENCHMARK)
  message(FATAL_ERROR "bench_smoke: give -DBENCHMARK=<binary>")
endif()
set(arguments --benchmark_min_time=0.01 --benchmark_format=json)
if(FILTER)
  list(APPEND arguments "--benchmark_filter=${FILTER}")
endif()
execute_process(COMMAND ${BENCHMARK} ${arguments}
                OUTPUT_VARIABLE report ERROR_VARIABLE errors RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "bench_smoke: ${BENCHMARK} exited with ${status}:\n${errors}")
endif()

string(JSON count ERROR_VARIABLE problem LENGTH "${report}" benchmarks)
if(problem)
  message(FATAL_ERROR "bench_smoke: ${BENCHMARK} wrote no readable JSON report (${problem}):\n"
                      "${report}\n${errors}")
endif()
if(count EQUAL 0)
  message(FATAL_ERROR "bench_smoke: ${BENCHMARK} ran no benchmark (filter '${FILTER}')")
endif()

# Members of a run that are not counters.
set(not_counters name family_index per_family_instance_index run_name run_type repetitions
                 repetition_index threads time_unit label aggregate_name aggregate_unit
                 error_occurred error_message)
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${report}" benchmarks ${i} name)
  string(JSON error ERROR_VARIABLE absent GET "${report}" benchmarks ${i} error_occurred)
  if(NOT absent AND error)
    string(JSON why ERROR_VARIABLE absent GET "${report}" benchmarks ${i} error_message)
    message(FATAL_ERROR "bench_smoke: ${name} failed: ${why}")
  endif()
  string(JSON members LENGTH "${report}" benchmarks ${i})
  math(EXPR last_member "${members} - 1")
  set(shown "")
  foreach(j RANGE ${last_member})
    string(JSON key MEMBER "${report}" benchmarks ${i} ${j})
    if(key IN_LIST not_counters)
      continue()
    endif()
    string(JSON type TYPE "${report}" benchmarks ${i} ${key})
    string(JSON value GET "${report}" benchmarks ${i} ${key})
    # Times and iterations are positive; a counter may be zero (scaling_bench's `contact` of
    # vehicles that never touch) but never negative.
    if(key MATCHES "^(real_time|cpu_time|iterations)$")
      if(NOT type STREQUAL "NUMBER" OR NOT value GREATER 0)
        message(FATAL_ERROR "bench_smoke: ${name}: ${key} is ${value} (${type}), not a positive "
                            "number")
      endif()
    elseif(NOT type STREQUAL "NUMBER" OR value LESS 0)
      message(FATAL_ERROR "bench_smoke: ${name}: ${key} is ${value} (${type}), not a number >= 0")
    endif()
    string(APPEND shown " ${key}=${value}")
  endforeach()
  message(STATUS "${name}:${shown}")
endforeach()

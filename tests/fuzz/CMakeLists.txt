# libFuzzer targets (clang only; tools/scripts/sanitize.sh builds them with AddressSanitizer and
# UndefinedBehaviorSanitizer into build-asan/). Each reads one case text (fuzz_report: one result
# file) per input.
foreach(target fuzz_case_reader fuzz_check_simulate fuzz_report)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE smacfit::cli)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

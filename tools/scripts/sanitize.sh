#!/usr/bin/env bash
# The sanitizer run: smacfit built with clang at -O1 with AddressSanitizer and
# UndefinedBehaviorSanitizer into build-asan/, the command-line suites of build/ run against that
# program, the in-process robustness suites run sanitized, and a short fixed-time run of each
# libFuzzer target (tests/fuzz/, built into build-asan/fuzz/). Any sanitizer report (logged to
# build-asan/sanitizer-logs/) or fuzz finding (build-asan/fuzz-findings/) fails the run. Needs
# build/ (tools/scripts/build.sh) first; tools/test.sh runs both. The tree is also instrumented for
# libFuzzer, so that the fuzz targets link against the same libraries.
#
# What is sanitized (tests/robustness.md): every command-line suite
# but the browser test, through the sanitized program (reading, checking, simulating with the
# extensions, fitting, CRASH3, every writer), less its four long fits (the thread-count
# determinism fit, the articulated fit and the worked intersection and EDR examples: minutes
# under the sanitizers); the writer, text-check and fitter-failure suite, the units suite and the
# rules of the model's inputs (rules_test) in process; and the case reader in process through the
# fuzz targets. The Python module is not
# built here (an uninstrumented interpreter cannot load a sanitized module).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build-asan"
fuzz_seconds="${SMACFIT_FUZZ_SECONDS:-30}"

in_process=(robustness_test units_test rules_test)
command_line=(cli_test crash_cli_test fit_cli_test extensions_cli_test robustness_cli_test
              evidence_cli_test outputs_cli_test batch_cli_test report_test)
# Left out under the sanitizers: the long fits (minutes there, through code the other fits run),
# and the peak-memory test of a resumed batch (AddressSanitizer's quarantine keeps freed memory,
# so the program's peak grows with everything it ever allocated).
long_fits="JsonIsIdenticalForOneAndTwoThreads|FitOnAnArticulatedCaseRecoversTheSpeeds|IntersectionWorkedExampleRecoversItsTruth|EdrWorkedExampleRecoversItsTruth|TheMemoryOfAResumedBatchDoesNotGrowWithItsCases"
fuzzers=(fuzz_case_reader fuzz_check_simulate fuzz_report)

sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-O1 -g $sanitize -fsanitize=fuzzer-no-link" \
  -DSMACFIT_BUILD_BENCHMARKS=OFF -DSMACFIT_BUILD_FUZZERS=ON -DSMACFIT_BUILD_PYTHON=OFF >/dev/null
cmake --build "$build" -j2 --target smacfit "${in_process[@]}" "${fuzzers[@]}"

logs="$build/sanitizer-logs"
rm -rf "$logs" "$build/fuzz-findings"
mkdir -p "$logs" "$build/fuzz-findings"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:log_path=$logs/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$logs/ubsan"
joined() { local IFS='|'; echo "$*"; }
ctest --test-dir "$build" --output-on-failure -j2 -R "^($(joined "${in_process[@]}"))\\."
SMACFIT_TEST_BINARY="$build/tools/smacfit" ctest --test-dir "$root/build" --output-on-failure \
  -j2 -R "^($(joined "${command_line[@]}"))\\." -E "$long_fits"

# Fuzzing: each target from its seed corpus (the bundled cases and tests/fuzz/corpus) for a
# fixed time; a crash, leak, timeout or sanitizer report leaves its input in fuzz-findings/.
# The case targets start from the cases; the report target from saved results, which are longer.
for fuzzer in "${fuzzers[@]}"; do
  corpus="$build/fuzz-corpus/$fuzzer"
  mkdir -p "$corpus"
  seeds=("$root/tests/fuzz/corpus" "$root/cases")
  max_len=16384
  if [ "$fuzzer" = fuzz_report ]; then
    seeds=("$root/tests/fuzz/corpus-report")
    max_len=65536
  fi
  ASAN_OPTIONS="detect_leaks=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    "$build/fuzz/$fuzzer" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len="$max_len" -print_final_stats=1 -artifact_prefix="$build/fuzz-findings/$fuzzer-" \
    -dict="$root/tests/fuzz/case.dict" "$corpus" "${seeds[@]}" \
    >"$build/$fuzzer.log" 2>&1 || true
  grep -E "^stat::(number_of_executed_units|average_exec_per_sec|new_units_added)" \
    "$build/$fuzzer.log" | sed "s/^/$fuzzer: /"
done

status=0
if [ -n "$(ls -A "$logs")" ]; then
  echo "smacfit: sanitizer reports:" >&2
  cat "$logs"/* >&2
  status=1
fi
if [ -n "$(ls -A "$build/fuzz-findings")" ]; then
  echo "smacfit: the fuzzers found failing inputs (see build-asan/fuzz*.log):" >&2
  ls "$build/fuzz-findings" >&2
  status=1
fi
exit "$status"

// The cost of reading a case (tests/robustness.md, "The cost of reading a case"): time per MiB
// and the peak of the heap per byte of text, for cases growing to the 16 MiB limit and for
// bundled ones. The bound: at most 1 s per MiB and 64 bytes per byte. Run:
// build/bench/case_reader_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/counting_allocator.h"  // defines this executable's operator new
#include "tests/support/grown_text.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

using testing::grown_text;

std::string bundled(const std::string& name) {
  std::ifstream file(std::string(SMACFIT_SOURCE_DIR) + "/cases/" + name);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The size argument in 1/16 MiB.
std::size_t size_of(const benchmark::State& state) {
  return static_cast<std::size_t>(state.range(0)) * (1u << 16);
}

// Reads `text` as often as the benchmark asks; reports the time per MiB, the peak of the heap
// per byte (one more read, outside the timing) and the problems found.
void measure_reading(benchmark::State& state, const std::string& text) {
  std::size_t problems = 0;
  double seconds = 0;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    const CaseReadResult result = read_case_text(text, "case.yaml");
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    problems = result.diagnostics.size();
    benchmark::DoNotOptimize(result.case_file.scenario.vehicles.data());
  }
  const long peak = testing::peak_bytes_of([&] { (void)read_case_text(text, "case.yaml"); });
  const double mib = static_cast<double>(text.size()) / kMiB;
  state.counters["MiB"] = mib;
  state.counters["s_per_MiB"] = seconds / static_cast<double>(state.iterations()) / mib;
  state.counters["peak_bytes_per_byte"] =
      static_cast<double>(peak) / static_cast<double>(text.size());
  state.counters["problems"] = static_cast<double>(problems);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}

// `vehicles: [0,0,0,...]`: two bytes per value, the most values a text of its size can hold.
void BM_ReadFlowListOfZeros(benchmark::State& state) {
  measure_reading(
      state, grown_text(size_of(state), "format: smacfit/1\nname: big\nvehicles: [0", ",0", "]\n"));
}
BENCHMARK(BM_ReadFlowListOfZeros)->Arg(16)->Arg(64)->Arg(255)->Unit(benchmark::kMillisecond);

// A flow list as the item of a block list (yaml-cpp kept all its tokens until its end).
void BM_ReadFlowListInABlockList(benchmark::State& state) {
  measure_reading(state,
                  grown_text(size_of(state), "format: smacfit/1\nx-rows:\n  - [0", ",0", "]\n"));
}
BENCHMARK(BM_ReadFlowListInABlockList)->Arg(64)->Arg(255)->Unit(benchmark::kMillisecond);

// One map of many keys (each `x-k<n>: 0`).
void BM_ReadManyKeys(benchmark::State& state) {
  measure_reading(
      state, grown_text(size_of(state), "format: smacfit/1\nname: big\nvehicles: []\nstart: {}\n",
                        "x-k{}: 0\n", ""));
}
BENCHMARK(BM_ReadManyKeys)->Arg(4)->Arg(16)->Arg(64)->Arg(255)->Unit(benchmark::kMillisecond);

// The EDR example with its longitudinal delta-V channel grown to many rows (refused past
// 10000 rows, with their count).
void BM_ReadLargeEdrTable(benchmark::State& state) {
  const std::string example = bundled("edr-synthetic.yaml");
  const std::string key = "longitudinal: [";
  const std::size_t at = example.find(key) + key.size();
  const std::string head = example.substr(0, at) + "[0.000, 0 km/h]";
  const std::string tail = example.substr(example.find('\n', at));
  measure_reading(state, grown_text(size_of(state), head, ", [0.001, -4 km/h]", "]" + tail));
}
BENCHMARK(BM_ReadLargeEdrTable)->Arg(1)->Arg(16)->Arg(224)->Unit(benchmark::kMillisecond);

void BM_ReadBundledCase(benchmark::State& state, const std::string& name) {
  measure_reading(state, bundled(name));
}
BENCHMARK_CAPTURE(BM_ReadBundledCase, ricsac_01, std::string("ricsac-01.yaml"));
BENCHMARK_CAPTURE(BM_ReadBundledCase, edr_synthetic, std::string("edr-synthetic.yaml"));

}  // namespace
}  // namespace smacfit

BENCHMARK_MAIN();

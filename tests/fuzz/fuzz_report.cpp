// libFuzzer target: what `smacfit report RESULT --svg --html` does with any file given as a
// saved result: read it as hostile input (tools/report/result_checks.h) and, when it passes, draw
// the scene diagram and the report page. Seeds: results of the bundled cases (tests/fuzz/corpus/
// report/) and the hostile results of the CLI suite.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tools/report/html_report.h"
#include "tools/report/result_checks.h"
#include "tools/report/scene_svg.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const smacfit::ResultRead read = smacfit::read_result_text(text, "fuzz.json");
  if (!read.problems.empty() || !read.result.is_object()) return 0;
  (void)smacfit::scene_svg(read.result);
  (void)smacfit::html_report(read.result);
  return 0;
}

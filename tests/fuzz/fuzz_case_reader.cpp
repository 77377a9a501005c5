// libFuzzer target: the case reader and `smacfit check` on any text. Reading never crashes,
// whatever the bytes: a case is read, or its problems are reported.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tools/case/case_reader.h"
#include "tools/case/case_rules.h"
#include "tools/case/case_summary.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const smacfit::CaseReadResult read = smacfit::read_case_text(text, "fuzz.yaml");
  for (const smacfit::Diagnostic& d : read.diagnostics) (void)d.to_string();
  if (!read.ok()) return 0;
  (void)smacfit::describe_case(read.case_file);
  for (const smacfit::CaseCommand command :
       {smacfit::CaseCommand::Simulate, smacfit::CaseCommand::Crash, smacfit::CaseCommand::Fit}) {
    for (const smacfit::Diagnostic& d : smacfit::case_problems(read.case_file, command)) {
      (void)d.to_string();
    }
  }
  return 0;
}

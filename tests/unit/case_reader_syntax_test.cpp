// The case reader against the case-format contract, the document: one test per class of error
// of the text itself (YAML syntax, unknown and duplicate keys, types, units, required fields,
// the format's version), numbers and files the reader once misread, and what YAML allows and a
// case does not.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/case_reader_support.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

using testing::after;
using testing::all_diagnostics;
using testing::expect_diagnostic;
using testing::expect_only_diagnostic;
using testing::kMinimal;
using testing::position_of;
using testing::read;

// ---- One test per class of error -----------------------------------------------------------

TEST(CaseReaderErrors, YamlSyntaxErrorHasParserPosition) {
  const std::string text = R"(format: smacfit/1
name: bad
vehicles:
  - id: V1
    mass: [1500, 2
start: {}
)";
  const CaseReadResult result = read(text);
  ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  const Diagnostic& diagnostic = result.diagnostics[0];
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(diagnostic.field, "");
  EXPECT_NE(diagnostic.message.find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(diagnostic.line, 6) << diagnostic.to_string();
  EXPECT_EQ(diagnostic.column, 6) << diagnostic.to_string();
}

TEST(CaseReaderErrors, UnknownField) {
  std::string text = kMinimal;
  text.replace(text.find("    yaw_inertia"), 0, "    descripton: typo\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].descripton", {6, 5},
                         "unknown field 'descripton' (did you mean 'description'?)");
}

TEST(CaseReaderErrors, UnknownTopLevelField) {
  const std::string text = kMinimal + "evidense: {}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidense", {16, 1}, "did you mean 'evidence'");
}

TEST(CaseReaderErrors, DuplicateKey) {
  std::string text = kMinimal;
  text.replace(text.find("    yaw_inertia"), 0, "    mass: 1600\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].mass", {6, 5}, "duplicate key 'mass'");
  // The first occurrence is the one kept.
}

TEST(CaseReaderErrors, WrongUnitForTheField) {
  std::string text = kMinimal;
  text.replace(text.find("mass: 1500"), 10, "mass: 35 mph");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].mass", {5, 11}, "mass (kg)");
  const std::string& message = result.diagnostics[0].message;
  EXPECT_NE(message.find("'mph'"), std::string::npos) << message;
  EXPECT_NE(message.find("kg, g, lb"), std::string::npos) << message;
}

TEST(CaseReaderErrors, UnitOnADimensionlessField) {
  const std::string text = kMinimal + "surface: {friction: 0.7 m}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "surface.friction", position_of(text, "0.7 m"), "dimensionless");
}

TEST(CaseReaderErrors, WrongType) {
  std::string text = kMinimal;
  text.replace(text.find("width: 1.8"), 10, "width: {value: 1.8}");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].geometry.width", {9, 14}, "got a map");
  EXPECT_NE(result.diagnostics[0].message.find("length (m)"), std::string::npos);
}

TEST(CaseReaderErrors, WrongTypeForASection) {
  const std::string text = kMinimal + "evidence: [1, 2]\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidence", {16, 11}, "expected a map");
}

TEST(CaseReaderErrors, MissingRequiredFieldPointsAtTheParentMap) {
  std::string text = kMinimal;
  text.erase(text.find("    yaw_inertia: 2500\n"), 22);
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].yaw_inertia", {4, 5}, "required field is missing");
}

TEST(CaseReaderErrors, MissingTopLevelSections) {
  const CaseReadResult result = read("format: smacfit/1\n");
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "name", {1, 1}, "required field is missing");
  expect_diagnostic(result, "vehicles", {1, 1}, "required field is missing");
  expect_diagnostic(result, "start", {1, 1}, "required field is missing");
}

TEST(CaseReaderErrors, WrongFormatVersion) {
  std::string text = kMinimal;
  text.replace(0, 17, "format: smacfit/2");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "format", {1, 9}, "must be \"smacfit/1\", got \"smacfit/2\"");
}

// ---- Numbers and files the reader once misread ----------------------------------------------

// Was: "'1e400' does not start with a number".
TEST(CaseReaderErrors, NumbersBeyondTheRangeOfADoubleAreNotFinite) {
  std::string text = kMinimal;
  text.replace(text.find("mass: 1500"), 10, "mass: 1e400");
  text.replace(text.find("yaw_inertia: 2500"), 17, "yaw_inertia: -1e400 kg m^2");
  const CaseReadResult result = read(text);
  expect_diagnostic(result, "vehicles[0].mass", after(text, "mass: "),
                    "must be a finite number, got 1e400 (beyond the range of a double");
  expect_diagnostic(result, "vehicles[0].yaw_inertia", after(text, "yaw_inertia: "),
                    "'-1e400 kg m^2' is not a finite number");
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
}

// A number too small for a double is what strtod makes of it: here 0, refused as a mass.
TEST(CaseReaderErrors, NumbersBelowTheRangeOfADoubleAreZero) {
  std::string text = kMinimal;
  text.replace(text.find("mass: 1500"), 10, "mass: 1e-400");
  expect_only_diagnostic(read(text), "vehicles[0].mass", after(text, "mass: "),
                         "must be > 0 kg, got 1e-400");
}

class CaseFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("case_reader_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// Was: "the file has 16777217 bytes": the count of the bytes read, not the file's size.
TEST_F(CaseFileTest, ATooLargeFileIsRefusedWithItsSize) {
  const std::filesystem::path path = dir_ / "big.yaml";
  std::ofstream(path).close();
  std::filesystem::resize_file(path, 20u << 20);
  const CaseReadResult result = read_case_file(path.string());
  ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  EXPECT_EQ(result.diagnostics[0].message,
            "the file has 20,971,520 bytes, more than the 16 MiB (16,777,216 bytes) a case may "
            "have");
}

// Was: `smacfit check` on a FIFO waited for a writer forever.
TEST_F(CaseFileTest, AFifoOrADirectoryIsRefusedWithoutBlocking) {
  const std::filesystem::path fifo = dir_ / "case.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CaseReadResult from_fifo = read_case_file(fifo.string());
  ASSERT_EQ(from_fifo.diagnostics.size(), 1u) << all_diagnostics(from_fifo);
  EXPECT_EQ(from_fifo.diagnostics[0].to_string(),
            fifo.string() + ": not a regular file (a pipe); a case is read from a file");
  const CaseReadResult from_directory = read_case_file(dir_.string());
  ASSERT_EQ(from_directory.diagnostics.size(), 1u) << all_diagnostics(from_directory);
  EXPECT_NE(from_directory.diagnostics[0].message.find("not a regular file (a directory)"),
            std::string::npos);
}

// ---- What YAML allows and a case does not ---------------------------------------------------

// Was: blamed on the aliased map's key. Merge keys are not part of YAML 1.2 (nor of the format).
TEST(CaseReaderErrors, MergeKeysAreRefusedAtTheKey) {
  std::string text = kMinimal;
  text.replace(text.find("    mass: 1500"), 0, "    <<: {mass: 1500}\n");
  expect_only_diagnostic(read(text), "vehicles[0].<<", position_of(text, "<<"),
                         "merge keys (<<) are not supported; write the fields out");
  // Through an alias: the merge key is the problem, not the alias.
  std::string aliased = "x-base: &base {mass: 1500}\n" + kMinimal;
  aliased.replace(aliased.find("    mass: 1500"), 0, "    <<: *base\n");
  expect_only_diagnostic(read(aliased), "vehicles[0].<<", position_of(aliased, "<<"),
                         "merge keys (<<) are not supported");
}

// A collection reused through an alias is reported where the alias is: that is what to edit.
TEST(CaseReaderErrors, ARepeatedCollectionIsReportedAtTheAlias) {
  const std::string text = kMinimal + "x-a: &shape [1, 2]\nx-b: *shape\n";
  expect_only_diagnostic(read(text), "x-b", position_of(text, "*shape"),
                         "a list or map repeated through a YAML alias (*name); write it out");
}

// Was: "YAML syntax error: bad file" past about 500 levels (yaml-cpp's recursion guard).
TEST(CaseReaderErrors, NestingDeeperThanTheLimitIsRefusedWhereItGoesTooDeep) {
  for (const int depth : {65, 600, 100000}) {
    const std::string text =
        "format: smacfit/1\nx-deep: " + std::string(depth, '[') + std::string(depth, ']') + "\n";
    const CaseReadResult result = read(text);
    ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
    const Diagnostic& diagnostic = result.diagnostics[0];
    // The root map is the first level, x-deep's lists the next 63; the 64th list is too deep.
    EXPECT_EQ(diagnostic.line, 2);
    EXPECT_EQ(diagnostic.column, 9 + 63) << diagnostic.to_string();
    EXPECT_EQ(diagnostic.message,
              "lists and maps nested more than 64 deep; a case needs far fewer");
  }
  std::string block = "format: smacfit/1\n";
  for (int level = 0; level < 70; ++level) block += std::string(2 * level, ' ') + "x-a:\n";
  const CaseReadResult result = read(block);
  ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  EXPECT_NE(result.diagnostics[0].message.find("nested more than 64 deep"), std::string::npos);
  // 63 levels below the root are read.
  const std::string deepest =
      "format: smacfit/1\nx-deep: " + std::string(63, '[') + std::string(63, ']') + "\n";
  for (const Diagnostic& diagnostic : read(deepest).diagnostics) {
    EXPECT_EQ(diagnostic.message.find("nested"), std::string::npos) << diagnostic.to_string();
  }
}

// Was: printed raw to the terminal and into the Markdown report (a raw NUL turned "\0b" into a
// backspace). Written raw or as an escape, a control character is refused, located.
TEST(CaseReaderErrors, ControlCharactersAreRefusedInEveryScalar) {
  struct Example {
    std::string from, to, field, at, code;
  };
  const std::vector<Example> examples = {
      {"name: minimal", "name: mini\x1b[31mmal", "name", "\x1b", "U+001B"},
      {"name: minimal", "name: \"mini\\emal\"", "name", "\"mini", "U+001B"},
      {"name: minimal", "name: \"mini\\0b\"", "name", "\"mini", "U+0000"},
      {"name: minimal", std::string("name: mini\0b", 12), "name", std::string("\0", 1), "U+0000"},
      {"id: V1", "id: \"V\\a1\"", "vehicles[0].id", "\"V", "U+0007"},
      {"id: V1",
       "id: 'V\x7f"
       "1'",
       "vehicles[0].id", "\x7f", "U+007F"},
      {"id: V1", "id: \"V\\u009b1\"", "vehicles[0].id", "\"V", "U+009B"},
      {"id: V1", "id: \"V1\\r\"", "vehicles[0].id", "\"V1", "U+000D"},
  };
  for (const Example& example : examples) {
    std::string text = kMinimal;
    text.replace(text.find(example.from), example.from.size(), example.to);
    const CaseReadResult result = read(text);
    expect_only_diagnostic(result, example.field, position_of(text, example.at),
                           "contains the control character " + example.code + ";");
  }
  // In a key: tab and line feed too.
  const std::string key = kMinimal + "\"x-a\\tb\": 1\n";
  expect_only_diagnostic(read(key), "", position_of(key, "\"x-a"),
                         "a key contains the control character U+0009");
  // Outside any value.
  const std::string comment = kMinimal + "# a comment \x07\n";
  expect_only_diagnostic(read(comment), "", position_of(comment, "\x07"),
                         "the control character U+0007 is not accepted anywhere in a case file");
  // Tab and line feed are text in values.
  const std::string notes = kMinimal + "notes: \"a\\tb\"\nx-text: |\n  two\n  lines\n";
  const CaseReadResult accepted = read(notes);
  EXPECT_TRUE(accepted.ok()) << all_diagnostics(accepted);
  EXPECT_EQ(accepted.case_file.scenario.notes, "a\tb");
}

// More raw control characters than could be listed (a binary file, a stream of them): refused at
// the first before parsing, with their count. Placing and parsing each took 38 bytes of memory
// per byte of text (630 MB for 16 MiB) to report the same. A thousand are still attributed
// to their fields.
TEST(CaseReaderErrors, ManyControlCharactersAreRefusedAtTheFirstUnparsed) {
  std::string text = kMinimal;
  text.replace(text.find("name: minimal"), 13, "name: mini" + std::string(5000, '\x01') + "mal");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "", position_of(text, "\x01"),
                         "the control character U+0001, and 4,999 more: no text of a case may "
                         "hold one (only tab and line feed, in values); the file is not read "
                         "further");
  std::string thousand = kMinimal;
  thousand.replace(thousand.find("name: minimal"), 13, "name: mini" + std::string(1000, '\x1b'));
  expect_only_diagnostic(read(thousand), "name", position_of(thousand, "\x1b"),
                         "contains the control character U+001B;");
}

// Only the first document of a file is read, and what follows must be YAML too: more documents,
// each begun with `---`, comments. A JSON case followed by garbage, or text after a `...` line,
// was read as if the garbage were not there.
TEST(CaseReaderErrors, TextAfterTheCasesDocumentMustBeYaml) {
  const std::string json = R"({"format": "smacfit/1", "name": "j", "vehicles": [{"id": "V1",
 "mass": 1500, "yaw_inertia": 2500, "geometry": {"length": 4.5, "width": 1.8,
 "cg_to_front": 2.2, "wheelbase": 2.7, "cg_to_front_axle": 1.2, "track": 1.5}}],
 "start": {"V1": {"speed": 10}}})";
  ASSERT_TRUE(read(json + "\n").ok()) << all_diagnostics(read(json + "\n"));
  const std::string garbage = json + " garbage here [[[\n";
  expect_only_diagnostic(read(garbage), "", position_of(garbage, "garbage"),
                         "YAML syntax error: did not find expected <document start> after the "
                         "case's document (the first of the file, which is read; what follows "
                         "may only be more YAML documents, each begun with ---)");
  const std::string twice = json + "\n" + json + "\n";
  expect_only_diagnostic(read(twice), "", {5, 1}, "did not find expected <document start>");
  const std::string ended = kMinimal + "...\nnot: [yaml at all\n";
  expect_only_diagnostic(read(ended), "", position_of(ended, "not: ["),
                         "did not find expected <document start> after the case's document");
  const std::string broken_second = kMinimal + "---\nkey: [1, 2\n";
  expect_only_diagnostic(read(broken_second), "", {18, 1},
                         "YAML syntax error: did not find expected ',' or ']' after the case's");
  const std::string deep_second =
      kMinimal + "---\n" + std::string(100, '[') + std::string(100, ']');
  expect_only_diagnostic(read(deep_second), "", {17, 65},
                         "nested more than 64 deep in a document after the case's");
  // Well-formed: later documents (not read), a `...` line, comments after it.
  for (const std::string& rest :
       {std::string("---\nanother: document\n---\n- [1, 2]\n...\n"),
        std::string("...\n# a comment\n\n"), std::string("...\n--- {a: 1}\n")}) {
    const CaseReadResult result = read(kMinimal + rest);
    EXPECT_TRUE(result.ok()) << rest << all_diagnostics(result);
    EXPECT_EQ(result.case_file.scenario.name, "minimal");
  }
}

// A list longer than any field may have is counted, not kept: its limit's message says how long
// it is.
TEST(CaseReaderErrors, AVeryLongListIsCountedButNotKept) {
  std::string text = kMinimal;
  std::string points;
  for (int i = 0; i < 25000; ++i) points += i == 0 ? "0" : ",0";
  text.replace(text.find("    mass: 1500"), 0, "    x-list: [" + points + "]\n");
  text += "evidence:\n  marks:\n    - {vehicle: V1, wheel: LF, points: [" + points + "]}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidence.marks[0].points", after(text, "points: "),
                         "at most 10000 points, got 25000");
}

// Anchors and aliases among the items not kept: counted like any other item.
TEST(CaseReader, AliasesPastTheItemsKeptAreCounted) {
  std::string zeros;
  for (int i = 0; i < 10000; ++i) zeros += "0, ";
  const std::string text = kMinimal + "x-list: [" + zeros + "&s a, *s, {*s: 1}]\nx-b: *s\n";
  const CaseReadResult result = read(text);
  EXPECT_TRUE(result.ok()) << all_diagnostics(result);
}

TEST(CaseReaderErrors, AtMostAThousandProblemsAreListed) {
  std::string text = kMinimal;
  for (int i = 0; i < 1500; ++i) text += "k" + std::to_string(i) + ": 0\n";
  const CaseReadResult result = read(text);
  ASSERT_EQ(result.diagnostics.size(), 1001u);
  EXPECT_EQ(result.diagnostics.back().message,
            "and 500 more problems from here on, not listed (at most 1000 are)");
  EXPECT_EQ(result.diagnostics.back().line, 16 + 1000);
  EXPECT_EQ(result.unlisted_problems, 500u);
  EXPECT_EQ(result.problem_count(), 1500u);
  EXPECT_EQ(read(kMinimal + "k: 0\n").problem_count(), 1u);
}

}  // namespace
}  // namespace smacfit

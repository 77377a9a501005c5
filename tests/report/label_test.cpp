// Labels that never overlap: for every bundled case, the scene diagram of `simulate` and of a
// short `fit` (two starts), and the EDR plots of the HTML page, parsed with expat; each text
// element's box estimated as the drawing estimates it (tools/report/label_placement.h), with
// its font size, anchor and weight as inherited, rotated with its transform; no two boxes may
// overlap. And the placement itself: deterministic, clear of what came before, a leader when a
// label moved far.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "tests/report/report_test_support.h"
#include "tools/report/label_placement.h"

namespace smacfit::testing {
namespace {

struct TextItem {
  std::string text;
  LabelBox box;
};

// The text's inherited presentation attributes.
struct TextStyle {
  double font_size = 16;  // SVG's default, px
  std::string anchor = "start";
  bool bold = false;
};

// A box rotated about (cx, cy) by a multiple of 90 degrees (SVG: clockwise positive, y down).
LabelBox rotated(const LabelBox& b, double degrees, double cx, double cy) {
  const int quarter = ((static_cast<int>(std::lround(degrees / 90.0)) % 4) + 4) % 4;
  if (quarter == 0) return b;
  LabelBox out{1e300, 1e300, -1e300, -1e300};
  for (const auto& [x, y] : {std::pair{b.left, b.top}, std::pair{b.right, b.top},
                             std::pair{b.left, b.bottom}, std::pair{b.right, b.bottom}}) {
    double dx = x - cx, dy = y - cy;
    for (int q = 0; q < quarter; ++q) std::tie(dx, dy) = std::pair{-dy, dx};
    out.left = std::min(out.left, cx + dx);
    out.right = std::max(out.right, cx + dx);
    out.top = std::min(out.top, cy + dy);
    out.bottom = std::max(out.bottom, cy + dy);
  }
  return out;
}

void collect_texts(const XmlElement& e, TextStyle style, std::vector<TextItem>* out) {
  if (!e.attribute("font-size").empty()) style.font_size = std::stod(e.attribute("font-size"));
  if (!e.attribute("text-anchor").empty()) style.anchor = e.attribute("text-anchor");
  if (!e.attribute("font-weight").empty()) style.bold = e.attribute("font-weight") == "bold";
  if (e.name == "text") {
    LabelBox box = text_box(std::stod(e.attribute("x")), std::stod(e.attribute("y")), e.text,
                            style.font_size, style.anchor, style.bold);
    std::smatch m;
    const std::string transform = e.attribute("transform");
    static const std::regex kRotate(R"(rotate\(\s*(-?[\d.]+)\s+(-?[\d.]+)\s+(-?[\d.]+)\s*\))");
    if (std::regex_search(transform, m, kRotate)) {
      box = rotated(box, std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
    }
    out->push_back({e.text, box});
  }
  for (const auto& child : e.children) collect_texts(*child, style, out);
}

// Every pair of text elements of `svg` whose boxes overlap, as "a" / "b" lines.
std::vector<std::string> overlapping_texts(const std::string& svg) {
  const XmlDocument doc = parse_xml(svg);
  EXPECT_EQ(doc.error, "");
  std::vector<TextItem> texts;
  if (doc.root) collect_texts(*doc.root, {}, &texts);
  EXPECT_GT(texts.size(), 0u);
  std::vector<std::string> clashes;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    for (std::size_t j = i + 1; j < texts.size(); ++j) {
      if (texts[i].box.overlaps(texts[j].box)) {
        clashes.push_back("\"" + texts[i].text + "\" over \"" + texts[j].text + "\"");
      }
    }
  }
  return clashes;
}

// The standalone SVG elements inlined in an HTML page of a given class.
std::vector<std::string> inline_svgs(const std::string& html, const std::string& cls) {
  std::vector<std::string> svgs;
  const std::string open = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"" + cls + "\"";
  for (std::size_t at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
    const std::size_t end = html.find("</svg>", at);
    svgs.push_back(html.substr(at, end + 6 - at));
  }
  return svgs;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

std::vector<std::string> bundled_cases() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(SMACFIT_SOURCE_DIR) / "cases")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class BundledCaseLabels : public ReportTestDir,
                          public ::testing::WithParamInterface<std::string> {};

TEST_P(BundledCaseLabels, SimulateDiagramAndPlotsHaveNoOverlappingText) {
  const std::string case_path = bundled_case(GetParam() + ".yaml");
  ASSERT_EQ(smacfit("simulate '" + case_path + "' --svg '" + path("scene.svg") + "' --html '" +
                    path("report.html") + "'"),
            0)
      << err();
  EXPECT_EQ(joined(overlapping_texts(read_file(path("scene.svg")))), "");
  for (const std::string& plot : inline_svgs(read_file(path("report.html")), "edr-plot")) {
    EXPECT_EQ(joined(overlapping_texts(plot)), "");
  }
}

// A fit of the case with two starts (its best fit and alternatives drawn), where the case has
// a fit: one that `fit` refuses (exit 2: no unknowns, no evidence) has no fit diagram.
TEST_P(BundledCaseLabels, FitDiagramHasNoOverlappingText) {
  std::string text = read_file(bundled_case(GetParam() + ".yaml"));
  text = std::regex_replace(text, std::regex("\n  starts: [0-9]+"), "\n  starts: 2");
  write_file(path("case.yaml"), text);
  const int status =
      smacfit("fit '" + path("case.yaml") + "' --threads 2 --svg '" + path("fit.svg") + "'");
  if (status == 2) GTEST_SKIP() << "fit refuses this case: " << err();
  ASSERT_TRUE(status == 0 || status == 3) << err();
  EXPECT_EQ(joined(overlapping_texts(read_file(path("fit.svg")))), "");
}

INSTANTIATE_TEST_SUITE_P(Cases, BundledCaseLabels, ::testing::ValuesIn(bundled_cases()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// A vehicle's description too long for a column of the legend is drawn whole, on a row of its
// own, clear of every other text: it was cut at 58 characters ("make not in the public record
// (striki..." for RICSAC 8), losing which car struck and which was struck.
class LegendText : public ReportTestDir {};

TEST_F(LegendText, ALongVehicleDescriptionIsShownWholeOnARowOfItsOwn) {
  const std::string description =
      "intermediate car, make not in the public record (striking, front damage, towed from "
      "the scene)";
  write_file(path("case.yaml"),
             replaced(skid_case(false), "description: test car", "description: " + description));
  ASSERT_EQ(smacfit("simulate '" + path("case.yaml") + "' --svg '" + path("scene.svg") + "'"), 0)
      << err();
  const std::string svg = read_file(path("scene.svg"));
  EXPECT_NE(svg.find(">V1: " + description + "</text>"), std::string::npos);
  EXPECT_EQ(joined(overlapping_texts(svg)), "");
}

// The defect as reported: a parked car's rest label, the measured rest of the car that stopped
// beside it and a tire mark's label all at one place ("CAMRY measured rest" over "CIVIC", a
// mark's label under another label).
constexpr const char* kCrowdedCase = R"(format: smacfit/1
name: Crowded labels (report test)
surface:
  friction: 0.7
vehicles:
  - id: CAMRY
    description: sedan
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.8, width: 1.8, cg_to_front: 2.2, wheelbase: 2.8, cg_to_front_axle: 1.2, track: 1.55}
    controls:
      brake: {all: [[0, 0.9]]}
  - id: CIVIC
    description: parked compact
    mass: 1250
    yaw_inertia: 1900
    geometry: {length: 4.5, width: 1.75, cg_to_front: 2.0, wheelbase: 2.7, cg_to_front_axle: 1.1, track: 1.5}
start:
  CAMRY: {x: 0, y: 0, heading: 0, speed: 14}
  CIVIC: {x: 15, y: 2.88, heading: 0, speed: 0}
simulation:
  max_time: 5
evidence:
  rest:
    - {vehicle: CAMRY, x: 15, y: 0.6, heading: 0}
  marks:
    - {vehicle: CAMRY, wheel: LF, points: [[14.6, 1.95], [17, 1.9]]}
)";

class CrowdedLabels : public ReportTestDir {};

TEST_F(CrowdedLabels, LabelsAtOnePlaceAreMovedApartWithALeader) {
  write_file(path("case.yaml"), kCrowdedCase);
  ASSERT_EQ(smacfit("simulate '" + path("case.yaml") + "' --svg '" + path("scene.svg") + "'"), 0)
      << err();
  const std::string svg = read_file(path("scene.svg"));
  EXPECT_EQ(joined(overlapping_texts(svg)), "");
  for (const char* label : {">CAMRY measured rest<", ">CIVIC rest<", ">CAMRY LF mark<"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  EXPECT_NE(svg.find("<line class=\"leader\""), std::string::npos);
}

// A case with its road drawn (`site`, tests/data/intersection-site.yaml): the names of its road
// features are placed clear of the vehicles' labels and of each other.
class SiteLabels : public ReportTestDir {};

TEST_F(SiteLabels, TheRoadsLabelsOverlapNoOtherText) {
  const std::string case_path =
      std::string(SMACFIT_SOURCE_DIR) + "/tests/data/intersection-site.yaml";
  ASSERT_EQ(smacfit("simulate '" + case_path + "' --svg '" + path("scene.svg") + "'"), 0) << err();
  const std::string svg = read_file(path("scene.svg"));
  EXPECT_NE(svg.find(">verge</text>"), std::string::npos);
  EXPECT_EQ(joined(overlapping_texts(svg)), "");
}

TEST(LabelPlacement, SecondLabelAtTheSameSpotMovesClearAndFarOnesGetALeader) {
  LabelPlacer placer({0, 0, 200, 200});
  const LabelRequest first{100, 100, 100, 100, "V2 start", 11, "middle", true};
  const PlacedLabel a = placer.place(first);
  EXPECT_DOUBLE_EQ(a.x, 100);  // the first takes its preferred place
  EXPECT_DOUBLE_EQ(a.y, 100);
  EXPECT_FALSE(a.moved_far);
  const PlacedLabel b = placer.place({100, 100, 100, 100, "V1 LF mark", 9.5, "middle", false});
  EXPECT_FALSE(b.box.overlaps(a.box));
  EXPECT_FALSE(b.overlaps);
  EXPECT_TRUE(b.box.inside({0, 0, 200, 200}));
  // Many labels at one point: each one clear of all before it; the far ones get a leader
  // ending on their box.
  std::vector<LabelBox> boxes = {a.box, b.box};
  bool any_leader = false;
  for (int k = 0; k < 12; ++k) {
    const PlacedLabel c = placer.place({100, 100, 100, 100, "alt " + std::to_string(k), 9});
    for (const LabelBox& other : boxes) EXPECT_FALSE(c.box.overlaps(other)) << k;
    boxes.push_back(c.box);
    if (c.moved_far) {
      any_leader = true;
      EXPECT_GE(c.leader_x, c.box.left);
      EXPECT_LE(c.leader_x, c.box.right);
      EXPECT_GE(c.leader_y, c.box.top);
      EXPECT_LE(c.leader_y, c.box.bottom);
    }
  }
  EXPECT_TRUE(any_leader);
  // Deterministic: the same requests, the same places.
  LabelPlacer again({0, 0, 200, 200});
  again.place(first);
  const PlacedLabel b2 = again.place({100, 100, 100, 100, "V1 LF mark", 9.5, "middle", false});
  EXPECT_DOUBLE_EQ(b2.x, b.x);
  EXPECT_DOUBLE_EQ(b2.y, b.y);
}

TEST(LabelPlacement, TextBoxesFollowTheAnchorAndGrowWithTheText) {
  const LabelBox start = text_box(10, 50, "V1 rest", 12, "start", false);
  const LabelBox middle = text_box(10, 50, "V1 rest", 12, "middle", false);
  const LabelBox end = text_box(10, 50, "V1 rest", 12, "end", false);
  EXPECT_DOUBLE_EQ(start.left, 10);
  EXPECT_DOUBLE_EQ(end.right, 10);
  EXPECT_NEAR(0.5 * (middle.left + middle.right), 10, 1e-12);
  EXPECT_LT(start.top, 50);
  EXPECT_GT(start.bottom, 50);
  EXPECT_NEAR(start.bottom - start.top, 12, 1e-12);  // one em
  EXPECT_GT(text_width_em("V1 rest", true), text_width_em("V1 rest", false));
  EXPECT_GT(text_width_em("V1 measured rest", false), text_width_em("V1 rest", false));
  // "mu" is one character of two bytes.
  EXPECT_NEAR(text_width_em("\xce\xbc", false), 0.7, 1e-12);
}

}  // namespace
}  // namespace smacfit::testing

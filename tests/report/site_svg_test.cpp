// The road geometry of a case (`site`) in the scene diagram and the HTML report: drawn under
// what was measured and simulated (road edges under tire marks under vehicles), part of the
// diagram's extent, kept in the result so that `smacfit report` redraws it, and absent from
// the result of a case without one. The case: tests/data/intersection-site.yaml, whose kerbs and
// centre lines come from its survey, tests/data/intersection-site-survey.csv.
#include <gtest/gtest.h>

#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/report/report_test_support.h"
#include "tools/case/case_reader.h"
#include "tools/report/label_placement.h"

namespace smacfit::testing {
namespace {

std::string site_case() {
  return std::string(SMACFIT_SOURCE_DIR) + "/tests/data/intersection-site.yaml";
}

// The classes of the top-level groups of the diagram, in the order they are drawn.
std::vector<std::string> layer_order(const XmlElement& svg) {
  std::vector<std::string> layers;
  for (const auto& child : svg.children) {
    if (child->name == "g") layers.push_back(child->attribute("class"));
  }
  return layers;
}

std::ptrdiff_t position(const std::vector<std::string>& layers, const std::string& layer) {
  const auto it = std::find(layers.begin(), layers.end(), layer);
  EXPECT_NE(it, layers.end()) << layer;
  return it - layers.begin();
}

class SiteDiagram : public ReportTestDir {};

TEST_F(SiteDiagram, RoadEdgesAreDrawnUnderTheMarksAndTheVehicles) {
  ASSERT_EQ(smacfit("simulate '" + site_case() + "' --svg '" + path("scene.svg") + "' --html '" +
                    path("report.html") + "' --json '" + path("result.json") + "'"),
            0)
      << err();
  const XmlDocument doc = parse_xml(read_file(path("scene.svg")));
  ASSERT_EQ(doc.error, "");
  const std::vector<std::string> layers = layer_order(*doc.root);
  // Later in the file is drawn on top.
  EXPECT_LT(position(layers, "zones"), position(layers, "site"));
  EXPECT_LT(position(layers, "grid"), position(layers, "site"));
  EXPECT_LT(position(layers, "site"), position(layers, "evidence"));  // the tire marks
  EXPECT_LT(position(layers, "evidence"), position(layers, "paths"));
  EXPECT_LT(position(layers, "paths"), position(layers, "outlines"));  // the vehicles

  std::vector<const XmlElement*> lines, polygons;
  doc.root->collect([](const XmlElement& e) { return e.has_class("site-line"); }, &lines);
  doc.root->collect([](const XmlElement& e) { return e.has_class("site-polygon"); }, &polygons);
  ASSERT_EQ(lines.size(), 8u);     // the survey's four kerbs and four centre lines
  ASSERT_EQ(polygons.size(), 2u);  // the case's verge, the survey's drain (closed)
  EXPECT_EQ(lines[0]->attribute("data-name"), "EP1");
  EXPECT_EQ(lines[0]->attribute("points"), "-15,-2 0,-2 1.5,-3.5 1.5,-15");
  EXPECT_EQ(polygons[0]->attribute("data-name"), "verge");
  EXPECT_EQ(polygons[1]->attribute("data-name"), "DRAIN");
  EXPECT_EQ(polygons[1]->attribute("points"), "-6,-1.2 -5.4,-1.2 -5.4,-0.6 -6,-0.6");

  // The road's extent (-15 .. 25 by -15 .. 20) is within the plot, though the vehicles are not
  // near its ends.
  std::istringstream plot(doc.root->attribute("data-plot"));
  double x0 = 0, y0 = 0, w = 0, h = 0;
  plot >> x0 >> y0 >> w >> h;
  EXPECT_LT(x0, -15);
  EXPECT_LT(y0, -15);
  EXPECT_GT(x0 + w, 25);
  EXPECT_GT(y0 + h, 20);

  // The named feature is labelled; a survey's codes are not.
  const std::string svg = read_file(path("scene.svg"));
  EXPECT_NE(svg.find(">verge</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">EP1</text>"), std::string::npos);
  EXPECT_NE(svg.find("road geometry: edges, lane lines, kerbs (site)"), std::string::npos);

  // The HTML report inlines the same drawing, the moving vehicles' layer above it.
  const std::string html = read_file(path("report.html"));
  const std::size_t site = html.find("<g class=\"site\">");
  ASSERT_NE(site, std::string::npos);
  EXPECT_LT(site, html.find("<g class=\"outlines\">"));
  EXPECT_LT(site, html.find("<g id=\"smacfit-moving\">"));
  EXPECT_NE(html.find("points=\"-15,-2 0,-2 1.5,-3.5 1.5,-15\""), std::string::npos);
}

TEST_F(SiteDiagram, TheResultKeepsTheSiteAndItsSurveyAndReportRedrawsIt) {
  ASSERT_EQ(smacfit("simulate '" + site_case() + "' --json '" + path("result.json") + "' --svg '" +
                    path("scene.svg") + "'"),
            0)
      << err();
  const nlohmann::json result = nlohmann::json::parse(read_file(path("result.json")));
  const nlohmann::json& site = result["scene"]["site"];
  EXPECT_EQ(site["lines"].size(), 8u);
  EXPECT_EQ(site["polygons"].size(), 2u);
  EXPECT_EQ(site["lines"][0]["code"], "EP1");
  EXPECT_EQ(site["polygons"][0]["name"], "verge");
  EXPECT_EQ(site["survey"]["file"], "intersection-site-survey.csv");
  EXPECT_EQ(site["survey"]["points"], 29);
  EXPECT_EQ(site["survey"]["sha256"],
            sha256_hex(read_file(std::string(SMACFIT_SOURCE_DIR) +
                                 "/tests/data/intersection-site-survey.csv")));
  ASSERT_EQ(smacfit("report '" + path("result.json") + "' --svg '" + path("again.svg") + "'"), 0)
      << err();
  EXPECT_EQ(read_file(path("again.svg")), read_file(path("scene.svg")));
}

// The box of the points of a drawn element ("x,y x,y ..."), drawing units.
LabelBox points_box(const std::string& points) {
  std::istringstream in(points);
  double x = 0, y = 0;
  char comma = 0;
  LabelBox box{1e300, 1e300, -1e300, -1e300};
  while (in >> x >> comma >> y) {
    box = {std::min(box.left, x), std::min(box.top, y), std::max(box.right, x),
           std::max(box.bottom, y)};
  }
  return box;
}

// A road feature's label is clear of the vehicles and the tire marks: the skid case's car rests
// at the centre of a named verge and at the middle point of a named kerb, where their labels
// were drawn over it, and its tire mark runs along a named lane line. Each label lies clear of
// every vehicle outline and mark segment (the boxes the drawing uses), the verge's inside it.
TEST_F(SiteDiagram, RoadFeatureLabelsAreClearOfTheVehiclesAndMarks) {
  std::string text = skid_case(false);
  text =
      replaced(text, "fit:\n",
               "site:\n  lines:\n"
               "    - {name: kerb, points: [[10, 1.5], [16.5, 1.5], [23, 1.5]]}\n"
               "    - {name: lane line, points: [[2, -0.75], [8, -0.6], [14, 0.2]]}\n"
               "  polygons:\n"
               "    - {name: verge, points: [[9.5, -2.5], [23.5, -2.5], [23.5, 5.5], [9.5, 5.5]]}\n"
               "fit:\n");
  write_file(path("skid.yaml"), text);
  ASSERT_EQ(smacfit("simulate '" + path("skid.yaml") + "' --svg '" + path("scene.svg") + "'"), 0)
      << err();
  const XmlDocument doc = parse_xml(read_file(path("scene.svg")));
  ASSERT_EQ(doc.error, "");
  std::vector<const XmlElement*> drawn, labels, verge;
  doc.root->collect([](const XmlElement& e) { return e.has_class("outline"); }, &drawn);
  ASSERT_GE(drawn.size(), 2u);  // start and rest
  std::vector<LabelBox> obstacles;
  for (const XmlElement* e : drawn) obstacles.push_back(points_box(e->attribute("points")));
  std::vector<const XmlElement*> marks;
  doc.root->collect([](const XmlElement& e) { return e.has_class("mark"); }, &marks);
  ASSERT_EQ(marks.size(), 1u);
  std::istringstream mark(marks[0]->attribute("points"));
  std::vector<std::string> points{std::istream_iterator<std::string>(mark), {}};
  for (std::size_t i = 1; i < points.size(); ++i) {
    obstacles.push_back(points_box(points[i - 1] + " " + points[i]));
  }
  doc.root->collect(
      [](const XmlElement& e) {
        return e.has_class("label") &&
               (e.text == "kerb" || e.text == "lane line" || e.text == "verge");
      },
      &labels);
  ASSERT_EQ(labels.size(), 3u);
  doc.root->collect([](const XmlElement& e) { return e.attribute("data-name") == "verge"; },
                    &verge);
  ASSERT_EQ(verge.size(), 1u);
  const LabelBox area = points_box(verge[0]->attribute("points"));
  for (const XmlElement* l : labels) {
    const LabelBox box =
        text_box(std::stod(l->attribute("x")), std::stod(l->attribute("y")), l->text,
                 std::stod(l->attribute("font-size")), l->attribute("text-anchor"), false);
    for (const LabelBox& o : obstacles) EXPECT_FALSE(box.overlaps(o)) << l->text;
    if (l->text == "verge") {
      EXPECT_TRUE(box.inside(area));
    }
  }
}

// A case without a site has none in its result or its drawing: every other result is as it
// was (the golden tier holds them). RICSAC 1 is a bundled case without one.
TEST_F(SiteDiagram, ACaseWithoutASiteHasNone) {
  ASSERT_EQ(smacfit("simulate '" + bundled_case("ricsac-01.yaml") + "' --json '" +
                    path("result.json") + "' --svg '" + path("scene.svg") + "'"),
            0)
      << err();
  const nlohmann::json result = nlohmann::json::parse(read_file(path("result.json")));
  EXPECT_FALSE(result["scene"].contains("site"));
  EXPECT_EQ(read_file(path("scene.svg")).find("class=\"site"), std::string::npos);
}

}  // namespace
}  // namespace smacfit::testing

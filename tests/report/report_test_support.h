// Helpers of the report tests: the report cases, a test directory, parsing XML with expat
// (running smacfit and reading files: tests/support/cli_harness.h).
#pragma once

#include <expat.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_harness.h"

namespace smacfit::testing {

namespace fs = std::filesystem;

// A braked skid across a wet patch with measured rest, tire marks and a position, written in
// feet where `feet` (the same physical case either way).
inline std::string skid_case(bool feet) {
  auto length = [&](double metres) {
    std::ostringstream out;
    out.precision(12);
    if (feet) {
      out << '"' << metres / 0.3048 << " ft\"";
    } else {
      out << metres;
    }
    return out.str();
  };
  std::ostringstream out;
  out << "format: smacfit/1\n"
      << "name: Braked skid to rest (report test)\n"
      << "surface:\n  friction: 0.7\n  zones:\n    - name: wet patch\n      friction: 0.4\n"
      << "      polygon: [[" << length(12) << ", " << length(-4) << "], [" << length(22) << ", "
      << length(-4) << "], [" << length(22) << ", " << length(4) << "], [" << length(12) << ", "
      << length(4) << "]]\n"
      << "vehicles:\n  - id: V1\n    description: test car\n    mass: 1500\n"
      << "    yaw_inertia: 2500\n"
      << "    geometry: {length: " << length(4.6) << ", width: " << length(1.8)
      << ", cg_to_front: " << length(2.1) << ", wheelbase: " << length(2.7)
      << ", cg_to_front_axle: " << length(1.2) << ", track: " << length(1.5) << "}\n"
      << "    controls:\n      brake: {all: [[0, 0.9]]}\n      steer: [[0, 0], [0.5, 3]]\n"
      << "start:\n  V1: {x: 0, y: 0, heading: 0, speed: 16}\n"
      << "simulation:\n  max_time: 6\n"
      << "evidence:\n  rest:\n    - {vehicle: V1, x: " << length(16.5) << ", y: " << length(1.5)
      << ", heading: 12}\n"
      << "  positions:\n    - {vehicle: V1, x: " << length(8) << ", y: " << length(0.2) << "}\n"
      << "  marks:\n    - {vehicle: V1, wheel: LF, points: [[" << length(2) << ", " << length(-0.75)
      << "], [" << length(8) << ", " << length(-0.6) << "], [" << length(14) << ", " << length(0.2)
      << "]]}\n"
      << "fit:\n  unknowns: [{name: V1.speed, min: 8, max: 30}]\n  starts: 2\n";
  return out.str();
}

// A car into the right side of a braking tractor-semitrailer (testing::tractor_semitrailer()'s
// geometry with structures), which strikes the trailer only and twice; the car's steering is
// freed at its contact and a ground snag holds its front for 50 ms: every SMAC-87 output.
inline std::string articulated_case() {
  return R"(format: smacfit/1
name: Car into the side of a semitrailer (report test)
vehicles:
  - id: T1
    description: tractor
    mass: 8000
    yaw_inertia: 30000
    geometry: {length: 6.0, width: 2.5, cg_to_front: 2.0, wheelbase: 4.5, cg_to_front_axle: 1.5,
               track_front: 2.0, track_rear: 1.85}
    structure: {kv: 1.0e6}
    controls:
      brake: {all: [[0, 0], [1.0, 0.8]]}
    trailer:
      description: van semitrailer
      mass: 20000
      yaw_inertia: 366527
      geometry: {length: 14.6, width: 2.6, cg_to_front: 7.0, axle_x: -5.0, track: 1.85}
      hitch: {x: -2.7, trailer_x: 6.0}
      controls:
        brake: {all: [[0, 0], [1.0, 0.8]]}
      structure: {kv: 5.0e5}
  - id: V2
    description: car
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    structure: {kv: 7.0e5}
    steering: {mode: from_contact}
start:
  T1: {x: 0, y: 0, heading: 0, speed: 15, articulation: 2}
  V2: {x: -5, y: 6, heading: -90, speed: 12}
constraints:
  - name: snag
    between: [V2, ground]
    point: [2.1, 0]
    duration: 0.05
    linear: {stiffness: 1.0e6, max_impulse: 2000}
simulation:
  max_time: 5
)";
}

// A fresh directory for one test, removed afterwards, where smacfit runs.
class ReportTestDir : public CliHarness {
 protected:
  // Runs smacfit with the arguments; returns its exit status (stderr: err()).
  int smacfit(const std::string& arguments) const {
    return CliHarness::smacfit(arguments).exit_status;
  }
  std::string err() const { return read_file(dir_ / "stderr.txt"); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
};

// An XML element tree, as parsed by expat.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside
  std::vector<std::unique_ptr<XmlElement>> children;

  std::string attribute(const std::string& key) const {
    const auto it = attributes.find(key);
    return it == attributes.end() ? std::string() : it->second;
  }
  // Every element below (and including) this one that satisfies `predicate`.
  template <typename Predicate>
  void collect(Predicate predicate, std::vector<const XmlElement*>* out) const {
    if (predicate(*this)) out->push_back(this);
    for (const auto& child : children) child->collect(predicate, out);
  }
  bool has_class(const std::string& wanted) const {
    std::istringstream classes(attribute("class"));
    std::string c;
    while (classes >> c) {
      if (c == wanted) return true;
    }
    return false;
  }
};

struct XmlDocument {
  std::unique_ptr<XmlElement> root;
  std::string error;  // empty when the text is well-formed XML
};

inline XmlDocument parse_xml(const std::string& text) {
  struct State {
    XmlDocument document;
    std::vector<XmlElement*> stack;
  } state;
  XML_Parser parser = XML_ParserCreate("UTF-8");
  XML_SetUserData(parser, &state);
  XML_SetElementHandler(
      parser,
      [](void* data, const XML_Char* name, const XML_Char** attributes) {
        auto* s = static_cast<State*>(data);
        auto element = std::make_unique<XmlElement>();
        element->name = name;
        for (int i = 0; attributes[i] != nullptr; i += 2) {
          element->attributes[attributes[i]] = attributes[i + 1];
        }
        XmlElement* raw = element.get();
        if (s->stack.empty()) {
          s->document.root = std::move(element);
        } else {
          s->stack.back()->children.push_back(std::move(element));
        }
        s->stack.push_back(raw);
      },
      [](void* data, const XML_Char*) { static_cast<State*>(data)->stack.pop_back(); });
  XML_SetCharacterDataHandler(parser, [](void* data, const XML_Char* characters, int length) {
    auto* s = static_cast<State*>(data);
    if (!s->stack.empty()) {
      s->stack.back()->text.append(characters, static_cast<std::size_t>(length));
    }
  });
  if (XML_Parse(parser, text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_ERROR) {
    state.document.error = std::string(XML_ErrorString(XML_GetErrorCode(parser))) + " at line " +
                           std::to_string(XML_GetCurrentLineNumber(parser));
  }
  XML_ParserFree(parser);
  return std::move(state.document);
}

// The points of an SVG polygon or polyline.
inline std::vector<std::pair<double, double>> svg_points(const XmlElement& element) {
  std::vector<std::pair<double, double>> points;
  std::string text = element.attribute("points");
  for (char& c : text) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(text);
  double x = 0;
  double y = 0;
  while (in >> x >> y) points.emplace_back(x, y);
  return points;
}

// The text of the embedded result object of an HTML report.
inline std::string embedded_result(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"smacfit-result\">";
  const std::size_t begin = html.find(open);
  if (begin == std::string::npos) return "";
  const std::size_t end = html.find("</script>", begin);
  return html.substr(begin + open.size(), end - begin - open.size());
}

}  // namespace smacfit::testing

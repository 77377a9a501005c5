// Labels that do not overlap: each label's box estimated from its text and font size, and a
// deterministic placement that tries offsets around the preferred position, nearest first,
// until the box is free (tools/report/report.md, "Labels"). The tests estimate the boxes of a
// drawing's text elements with the same functions.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace smacfit {

// A text's box, in the units of its position and font size (y down).
struct LabelBox {
  double left = 0, top = 0, right = 0, bottom = 0;
  bool overlaps(const LabelBox& other) const;
  bool inside(const LabelBox& area) const;
};

// The advance width of `utf8` in em. Deliberately generous: the widths are those of DejaVu Sans
// (what "Helvetica, Arial, sans-serif" falls back to on a Linux without Helvetica, and wider
// than Helvetica or Arial for nearly every character), bold 10 % wider, any character beyond
// ASCII 0.65 em.
double text_width_em(std::string_view utf8, bool bold);

// The box of a text drawn at (x, baseline) with `font_size` and SVG's `text-anchor` ("start",
// "middle", "end"): from the ascender (0.76 em above the baseline) to the descender (0.24 em
// below).
LabelBox text_box(double x, double baseline, std::string_view text, double font_size,
                  std::string_view anchor, bool bold);

struct LabelRequest {
  double target_x = 0, target_y = 0;  // the point the label names
  double x = 0, y = 0;                // the preferred position (anchor point, baseline)
  std::string text;
  double font_size = 10;
  std::string anchor = "middle";
  bool bold = false;
};

struct PlacedLabel {
  double x = 0, y = 0;  // where it is drawn (anchor point, baseline)
  LabelBox box;
  bool moved_far = false;             // more than 1.5 box heights from the preferred position:
  double leader_x = 0, leader_y = 0;  // draw a leader from the target to this point of the box
  bool overlaps = false;  // no free position was found: it overlaps another label (never
                          // for the bundled cases; the tests check it)
};

// Places labels one after the other, each clear of the ones before and of the obstacles, and
// inside the area where it can be.
class LabelPlacer {
 public:
  explicit LabelPlacer(const LabelBox& area) : area_(area) {}
  void add_obstacle(const LabelBox& box) { taken_.push_back(box); }
  PlacedLabel place(const LabelRequest& label);
  // Whether `label` at its preferred position is inside the area and clear of every label and
  // obstacle (by the margin place() keeps), so that place() would leave it there.
  bool is_free(const LabelRequest& label) const;

 private:
  LabelBox area_;
  std::vector<LabelBox> taken_;
};

}  // namespace smacfit

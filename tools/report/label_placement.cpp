#include "tools/report/label_placement.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace smacfit {

namespace {

// DejaVu Sans advance widths of ASCII 32 .. 126, in 1/2048 em.
constexpr std::array<int, 95> kWidths = {
    651,  821,  942,  1716, 1303, 1946, 1597, 563,  799,  799,  1024, 1716, 651,  739,  651,  690,
    1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 690,  690,  1716, 1716, 1716, 1087,
    2048, 1401, 1405, 1430, 1577, 1294, 1178, 1587, 1540, 604,  604,  1343, 1141, 1767, 1532, 1612,
    1235, 1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799,  690,  799,  1716, 1024,
    1024, 1255, 1300, 1126, 1300, 1260, 721,  1300, 1298, 569,  569,  1186, 569,  1995, 1298, 1253,
    1300, 1300, 842,  1067, 803,  1298, 1212, 1675, 1212, 1212, 1075, 1303, 690,  1303, 1716};
constexpr double kBeyondAscii = 0.7;  // em, a character beyond ASCII (mu, degree sign, ...)
constexpr double kBoldFactor = 1.1;
constexpr double kAscent = 0.76;   // em above the baseline
constexpr double kDescent = 0.24;  // em below
constexpr double kPadding = 0.15;  // em kept free around a placed label

struct Offset {
  double dx, dy, distance;
};

// The offsets tried, nearest first: a grid of steps around the preferred position, `sx` and
// `sy` apart, out to 8 steps horizontally and 10 vertically.
std::vector<Offset> candidate_offsets(double sx, double sy) {
  std::vector<Offset> offsets;
  for (int j = -10; j <= 10; ++j) {
    for (int i = -8; i <= 8; ++i) {
      const double dx = i * sx;
      const double dy = j * sy;
      offsets.push_back({dx, dy, std::hypot(dx, dy)});
    }
  }
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const Offset& a, const Offset& b) { return a.distance < b.distance; });
  return offsets;
}

LabelBox shifted(const LabelBox& b, double dx, double dy) {
  return {b.left + dx, b.top + dy, b.right + dx, b.bottom + dy};
}

}  // namespace

bool LabelBox::overlaps(const LabelBox& o) const {
  return left < o.right && o.left < right && top < o.bottom && o.top < bottom;
}

bool LabelBox::inside(const LabelBox& area) const {
  return left >= area.left && right <= area.right && top >= area.top && bottom <= area.bottom;
}

double text_width_em(std::string_view utf8, bool bold) {
  double width = 0;
  for (const char c : utf8) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 32 && byte <= 126) {
      width += kWidths[byte - 32] / 2048.0;
    } else if ((byte & 0xC0) != 0x80 && byte >= 0x80) {
      width += kBeyondAscii;  // the first byte of a multi-byte character
    }
  }
  return bold ? width * kBoldFactor : width;
}

LabelBox text_box(double x, double baseline, std::string_view text, double font_size,
                  std::string_view anchor, bool bold) {
  const double width = text_width_em(text, bold) * font_size;
  const double left = anchor == "middle" ? x - 0.5 * width : anchor == "end" ? x - width : x;
  return {left, baseline - kAscent * font_size, left + width, baseline + kDescent * font_size};
}

bool LabelPlacer::is_free(const LabelRequest& label) const {
  const LabelBox box =
      text_box(label.x, label.y, label.text, label.font_size, label.anchor, label.bold);
  const double pad = kPadding * label.font_size;
  const LabelBox padded{box.left - pad, box.top - pad, box.right + pad, box.bottom + pad};
  return box.inside(area_) && std::none_of(taken_.begin(), taken_.end(),
                                           [&](const LabelBox& t) { return t.overlaps(padded); });
}

PlacedLabel LabelPlacer::place(const LabelRequest& label) {
  const LabelBox preferred =
      text_box(label.x, label.y, label.text, label.font_size, label.anchor, label.bold);
  const double height = preferred.bottom - preferred.top;
  const double width = preferred.right - preferred.left;
  // Clear by a margin of kPadding em, so that neighbours do not touch.
  const double pad = kPadding * label.font_size;
  const auto clashes = [&](const LabelBox& box) {
    const LabelBox padded{box.left - pad, box.top - pad, box.right + pad, box.bottom + pad};
    return static_cast<int>(std::count_if(taken_.begin(), taken_.end(),
                                          [&](const LabelBox& t) { return t.overlaps(padded); }));
  };
  // The first free position inside the area; failing that, the one with the fewest clashes.
  Offset chosen{0, 0, 0};
  int fewest = -1;
  for (const Offset& o : candidate_offsets(std::max(0.6 * height, 0.2 * width), 0.6 * height)) {
    const LabelBox box = shifted(preferred, o.dx, o.dy);
    const int n = clashes(box) + (box.inside(area_) ? 0 : 1000);
    if (fewest < 0 || n < fewest) {
      fewest = n;
      chosen = o;
    }
    if (n == 0) break;
  }
  PlacedLabel placed;
  placed.x = label.x + chosen.dx;
  placed.y = label.y + chosen.dy;
  placed.box = shifted(preferred, chosen.dx, chosen.dy);
  placed.overlaps = std::any_of(taken_.begin(), taken_.end(),
                                [&](const LabelBox& t) { return t.overlaps(placed.box); });
  placed.moved_far = chosen.distance > 1.5 * height;
  placed.leader_x = std::clamp(label.target_x, placed.box.left, placed.box.right);
  placed.leader_y = std::clamp(label.target_y, placed.box.top, placed.box.bottom);
  taken_.push_back(placed.box);
  return placed;
}

}  // namespace smacfit

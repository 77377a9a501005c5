// The writer of the scene diagram (tools/report/scene_svg.h), its methods in the files of their
// concept: scene_svg_layout.cpp (the plot's extent, scale and legend entries),
// scene_svg_vehicles.cpp (paths, outlines, crush, evidence, alternatives), scene_svg_frame.cpp
// (title, zones, road geometry, grid, axes glyph, scale bar, legend), scene_svg_labels.cpp (the
// labels placed clear of each other), scene_svg.cpp (the document). Internal to the diagram's
// files.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "tools/report/label_placement.h"
#include "tools/report/scene_svg.h"
#include "tools/report/scene_svg_data.h"

namespace smacfit::scene_svg_detail {

class SceneWriter {
 public:
  SceneWriter(const json& result, std::optional<UnitSystem> units)
      : s_(read_scene(result, units)) {}
  std::string write(const SceneSvgOptions& options);

 private:
  struct Extent {
    double min_x, min_y, max_x, max_y;  // user units
  };
  struct LegendEntry {
    std::string glyph;
    std::string colour;
    std::string text;
    int row = 0, column = 0;  // where it is drawn (legend_slots); column 0 of a full row if wide
  };

  void layout();
  Extent content_extent() const;
  void legend_entries();
  // Lays the entries out in two columns, a vehicle whose text does not fit its column on a row
  // of its own (shortened only past the legend's width); sets legend_rows_.
  void legend_slots();
  Pt u(const Pt& metres) const { return {metres.x * s_.k, metres.y * s_.k}; }
  std::string pts(const std::vector<Pt>& metres) const;
  std::string px(double pixels) const { return num(pixels / scale_); }
  std::vector<Pt> rectangle(const VehicleInfo& v, const Pose& pose) const;
  // The body a measured rest item is of: the vehicle, or its trailer.
  const VehicleInfo& measured_body(const Evidence::Rest& r) const {
    const VehicleInfo& v = s_.vehicles[r.vehicle];
    return r.trailer && !v.trailer.empty() ? v.trailer[0] : v;
  }
  std::vector<Pt> heading_mark(const VehicleInfo& v, const Pose& pose) const;

  void title(std::ostream& out) const;
  void zones(std::ostream& out) const;
  void site(std::ostream& out) const;
  void grid(std::ostream& out) const;
  void evidence(std::ostream& out) const;
  void paths(std::ostream& out) const;
  void time_ticks(std::ostream& out, const VehicleInfo& v) const;
  void alternatives(std::ostream& out) const;
  void outlines(std::ostream& out) const;
  void vehicle_labels() const;
  void outline(std::ostream& out, const VehicleInfo& v, const std::string& state_name,
               const OutlineState& state, int weight) const;
  void crush(std::ostream& out, const VehicleInfo& v, const std::string& state_name,
             const OutlineState& state) const;
  void trailer_outlines(std::ostream& out, const VehicleInfo& v, bool draw_start) const;
  void axes_glyph(std::ostream& out) const;
  void scale_bar(std::ostream& out) const;
  void legend(std::ostream& out) const;
  void legend_glyph(std::ostream& out, const LegendEntry& e, double gx, double gy) const;
  void legend_frame_note(std::ostream& out, double foot) const;
  // Queues a label naming the point `target` (user units), preferably drawn at `at`; `labels`
  // places them all, `priority` 0 first (tools/report/label_placement.h).
  void label(int priority, const Pt& target, const Pt& at, const std::string& text, double size_px,
             const std::string& colour, const char* anchor = "middle",
             const char* weight = "normal") const;
  void labels(std::ostream& out) const;
  // A road feature's label (`site`): queued with the places it may go, preferred first, each
  // tried clear of the vehicles' outlines and the tire marks (a polygon's inside it).
  void site_label(const SiteShape& shape, bool polygon) const;
  // Records the box of something drawn that a road feature's label must not cover (user units).
  void drawn(const std::vector<Pt>& user_points) const;

  SceneData s_;

  // Layout, user units.
  double x0_ = 0, y0_ = 0, w_ = 0, h_ = 0;  // the plot area
  double scale_ = 1;                        // px per user unit
  double view_x_ = 0, view_y_ = 0, view_w_ = 0, view_h_ = 0;
  double grid_step_ = 1;
  double bar_length_ = 1;
  double tick_interval_ = 0.1;  // s, dots on the CG paths
  std::vector<LegendEntry> legend_;
  int legend_rows_ = 0;

  struct PendingLabel {
    int priority = 0;
    Pt target, at;  // user units
    std::string text;
    double size_px = 10;
    std::string colour, anchor, weight;
    // A road feature's label: the positions tried in turn, each clear of `drawn_` and, for a
    // polygon, inside `within`; where none is, it is placed from the first as any other.
    std::vector<Pt> candidates;
    std::vector<Pt> within;
  };
  // Filled while the layers are written (which are const: they only write), placed last.
  mutable std::vector<PendingLabel> labels_;
  // The boxes of the vehicles' outlines and the tire marks' segments, as they are drawn.
  mutable std::vector<LabelBox> drawn_;
};

}  // namespace smacfit::scene_svg_detail

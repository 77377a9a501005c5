#include <algorithm>

#include "tools/report/label_placement.h"
#include "tools/report/scene_svg_writer.h"
#include "tools/report/text_format.h"

namespace smacfit::scene_svg_detail {

void SceneWriter::label(int priority, const Pt& target, const Pt& at, const std::string& text,
                        double size_px, const std::string& colour, const char* anchor,
                        const char* weight) const {
  labels_.push_back({priority, target, at, text, size_px, colour, anchor, weight});
}

// Every queued label, the vehicles' first, each clear of the labels placed before it and of the
// axes glyph, inside the plot where it fits; one moved far from what it names gets a leader.
void SceneWriter::labels(std::ostream& out) const {
  std::vector<PendingLabel> order = labels_;
  std::stable_sort(order.begin(), order.end(), [](const PendingLabel& a, const PendingLabel& b) {
    return a.priority < b.priority;
  });
  LabelPlacer placer({x0_, y0_, x0_ + w_, y0_ + h_});
  // The axes glyph's frame (axes_glyph): 96 x 84 px, 6 px inside the plot's top-left corner.
  placer.add_obstacle({x0_ + 6 / scale_, y0_ + 6 / scale_, x0_ + 102 / scale_, y0_ + 90 / scale_});
  out << "<g class=\"labels\">\n";
  for (const PendingLabel& l : order) {
    const double size = l.size_px / scale_;
    const PlacedLabel p = placer.place(
        {l.target.x, l.target.y, l.at.x, l.at.y, l.text, size, l.anchor, l.weight == "bold"});
    if (p.moved_far) {
      out << "<line class=\"leader\" x1=\"" << num(l.target.x) << "\" y1=\"" << num(l.target.y)
          << "\" x2=\"" << num(p.leader_x) << "\" y2=\"" << num(p.leader_y) << "\" stroke=\""
          << l.colour << "\" stroke-width=\"" << px(0.8) << "\" stroke-opacity=\"0.8\"/>\n";
    }
    out << "<text class=\"label\" x=\"" << num(p.x) << "\" y=\"" << num(p.y) << "\" font-size=\""
        << px(l.size_px) << "\" text-anchor=\"" << l.anchor << "\" font-weight=\"" << l.weight
        << "\" fill=\"" << l.colour << "\" stroke=\"#ffffff\" stroke-width=\"" << px(3)
        << "\" paint-order=\"stroke\">" << xml_escape(l.text) << "</text>\n";
  }
  out << "</g>\n";
}

}  // namespace smacfit::scene_svg_detail

// A small SVG writer for x-y figures whose x axis is not time: panels side by side or in a grid, each with its own
// axes (linear or log10), series drawn as markers and/or lines, optional vertical error bars (e.g. the spread over
// seeds) and a legend. For the Pareto fronts, Fig. 6 with spread and the scaling figure. Host-side.
#pragma once

#include <string>
#include <vector>

namespace rmpwbc::sim {

struct XySeries {
  std::string label;  // empty: not in the legend
  std::vector<double> x, y;
  std::vector<double> y_lo, y_hi;  // error bar ends (same length as y) or empty
  std::string color = "#1f77b4";
  bool line = true;
  double marker = 0.0;      // marker radius in px; 0: none
  bool hollow = false;      // marker outline only
  double opacity = 1.0;
  bool dashed = false;
};

struct XyPanel {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;  // log10 axes: non-positive values are not drawn
  std::vector<XySeries> series;
  std::vector<std::string> notes;  // lines of text under the legend
};

struct XyFigure {
  std::string title;
  std::vector<XyPanel> panels;
  int columns = 2;
  int panel_width = 480, panel_height = 340;
};

std::string renderXySvg(const XyFigure& figure);
void writeXySvg(const XyFigure& figure, const std::string& path);  // throws std::runtime_error on failure

}  // namespace rmpwbc::sim

// A tiny SVG writer for time-series figures: stacked panels sharing the x axis, one or more lines per panel,
// axis ticks and labels, optional shaded x interval (e.g. a push). Host-side, allocation is fine.
#pragma once

#include <string>
#include <vector>

namespace rmpwbc::sim {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::string color = "#1f77b4";
};

struct PlotPanel {
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<double> reference_lines;  // horizontal dashed lines (e.g. a command)
  bool legend_above = false;            // legend just above the frame, for data that runs along the top edge
};

struct PlotFigure {
  std::string title;
  std::string x_label = "time [s]";
  std::vector<PlotPanel> panels;
  double shade_from = 0.0, shade_to = 0.0;  // shaded x interval if shade_to > shade_from
  int width = 800, panel_height = 220;
};

std::string renderSvg(const PlotFigure& figure);
void writeSvg(const PlotFigure& figure, const std::string& path);  // throws std::runtime_error on failure

}  // namespace rmpwbc::sim

#include "sim_host/plot/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim_host/plot/svg_text.hpp"

namespace rmpwbc::sim {
namespace {

std::string num(double v) { return svg::number(v, 6); }
using svg::escape;
using svg::tickStep;

}  // namespace

std::string renderSvg(const PlotFigure& f) {
  const double left = 80, right = 20, top = 40, gap = 50, bottom = 50;
  const double pw = f.width - left - right;
  const double ph = f.panel_height;
  const double height = top + f.panels.size() * (ph + gap) - gap + bottom;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  for (const auto& p : f.panels)
    for (const auto& s : p.series)
      for (double x : s.x) {
        if (std::isfinite(x)) {
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
        }
      }
  if (!(x1 > x0)) {
    x0 = 0.0;
    x1 = 1.0;
  }
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f.width << "\" height=\"" << num(height)
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << num(f.width / 2.0) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << escape(f.title)
    << "</text>\n";
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const auto& p = f.panels[k];
    const double py = top + k * (ph + gap);
    double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
    for (const auto& s : p.series)
      for (double y : s.y)
        if (std::isfinite(y)) {
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
        }
    for (double r : p.reference_lines) {
      y0 = std::min(y0, r);
      y1 = std::max(y1, r);
    }
    if (!(y1 > y0)) {
      const double c = std::isfinite(y0) ? y0 : 0.0;
      y0 = c - 0.5;
      y1 = c + 0.5;
    }
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
    auto sx = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
    auto sy = [&](double y) { return py + ph - (y - y0) / (y1 - y0) * ph; };
    if (f.shade_to > f.shade_from) {
      o << "<rect x=\"" << num(sx(f.shade_from)) << "\" y=\"" << num(py) << "\" width=\""
        << num(std::max(1.0, sx(f.shade_to) - sx(f.shade_from))) << "\" height=\"" << num(ph)
        << "\" fill=\"#ffcc80\" opacity=\"0.6\"/>\n";
    }
    o << "<rect x=\"" << num(left) << "\" y=\"" << num(py) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
      << "\" fill=\"none\" stroke=\"black\"/>\n";
    const double ys = tickStep(y1 - y0, 5);
    for (double t = std::ceil(y0 / ys) * ys; t <= y1; t += ys) {
      o << "<line x1=\"" << num(left) << "\" x2=\"" << num(left + pw) << "\" y1=\"" << num(sy(t)) << "\" y2=\""
        << num(sy(t)) << "\" stroke=\"#ddd\"/>\n<text x=\"" << num(left - 6) << "\" y=\"" << num(sy(t) + 4)
        << "\" text-anchor=\"end\">" << num(std::abs(t) < 1e-12 * ys ? 0.0 : t) << "</text>\n";
    }
    const double xs = tickStep(x1 - x0, 8);
    for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-12; t += xs) {
      o << "<line x1=\"" << num(sx(t)) << "\" x2=\"" << num(sx(t)) << "\" y1=\"" << num(py + ph) << "\" y2=\""
        << num(py + ph + 5) << "\" stroke=\"black\"/>\n<text x=\"" << num(sx(t)) << "\" y=\"" << num(py + ph + 18)
        << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
    }
    o << "<text transform=\"translate(" << num(18) << "," << num(py + ph / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
      << escape(p.y_label) << "</text>\n";
    for (double r : p.reference_lines) {
      o << "<line x1=\"" << num(left) << "\" x2=\"" << num(left + pw) << "\" y1=\"" << num(sy(r)) << "\" y2=\""
        << num(sy(r)) << "\" stroke=\"#888\" stroke-dasharray=\"6,4\"/>\n";
    }
    double legend_x = left + 10;
    for (const auto& s : p.series) {
      o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1.5\" points=\"";
      const std::size_t n = std::min(s.x.size(), s.y.size());
      const std::size_t stride = std::max<std::size_t>(1, n / 4000);  // keep files small
      for (std::size_t i = 0; i < n; i += stride) {
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) o << num(sx(s.x[i])) << "," << num(sy(s.y[i])) << " ";
      }
      o << "\"/>\n<text x=\"" << num(legend_x) << "\" y=\"" << num(p.legend_above ? py - 6 : py + 16) << "\" fill=\""
        << s.color << "\">"
        << escape(s.label) << "</text>\n";
      legend_x += 12.0 + 7.0 * static_cast<double>(s.label.size());
    }
    if (k + 1 == f.panels.size()) {
      o << "<text x=\"" << num(left + pw / 2) << "\" y=\"" << num(py + ph + 38) << "\" text-anchor=\"middle\">"
        << escape(f.x_label) << "</text>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

void writeSvg(const PlotFigure& figure, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << renderSvg(figure);
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

}  // namespace rmpwbc::sim

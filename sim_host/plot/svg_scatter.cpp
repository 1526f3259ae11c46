#include "sim_host/plot/svg_scatter.hpp"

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

// An axis: data value -> [0, 1] of the panel's extent, linear or log10.
struct Axis {
  bool log = false;
  double lo = 0.0, hi = 1.0;  // in axis units (log10 of the value for a log axis)
  [[nodiscard]] bool drawable(double v) const { return std::isfinite(v) && (!log || v > 0.0); }
  [[nodiscard]] double unit(double v) const { return log ? std::log10(v) : v; }
  [[nodiscard]] double frac(double v) const { return (unit(v) - lo) / (hi - lo); }
};

Axis fitAxis(bool log, const std::vector<double>& values) {
  Axis a;
  a.log = log;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (a.drawable(v)) {
      lo = std::min(lo, a.unit(v));
      hi = std::max(hi, a.unit(v));
    }
  if (!(hi > lo)) {
    const double c = std::isfinite(lo) ? lo : 0.0;
    lo = c - 0.5;
    hi = c + 0.5;
  }
  const double pad = 0.05 * (hi - lo);
  a.lo = lo - pad;
  a.hi = hi + pad;
  return a;
}

void panel(std::ostringstream& o, const XyPanel& p, double ox, double oy, double w, double h) {
  const double left = 70, right = 15, top = 30, bottom = 50;
  const double pw = w - left - right, ph = h - top - bottom;
  std::vector<double> xs, ys;
  for (const XySeries& s : p.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
    ys.insert(ys.end(), s.y_lo.begin(), s.y_lo.end());
    ys.insert(ys.end(), s.y_hi.begin(), s.y_hi.end());
  }
  const Axis ax = fitAxis(p.log_x, xs);
  const Axis ay = fitAxis(p.log_y, ys);
  const auto sx = [&](double v) { return ox + left + ax.frac(v) * pw; };
  const auto sy = [&](double v) { return oy + top + ph - ay.frac(v) * ph; };
  o << "<text x=\"" << num(ox + left + pw / 2) << "\" y=\"" << num(oy + 18) << "\" text-anchor=\"middle\" font-size=\"13\">"
    << escape(p.title) << "</text>\n";
  o << "<rect x=\"" << num(ox + left) << "\" y=\"" << num(oy + top) << "\" width=\"" << num(pw) << "\" height=\""
    << num(ph) << "\" fill=\"none\" stroke=\"black\"/>\n";
  // Ticks in axis units; a log axis labels 10^k.
  const auto ticks = [](const Axis& a, int n) {
    std::vector<double> t;
    const double step = a.log ? std::max(1.0, std::round(tickStep(a.hi - a.lo, n))) : tickStep(a.hi - a.lo, n);
    for (double v = std::ceil(a.lo / step) * step; v <= a.hi + 1e-12; v += step) t.push_back(v);
    return t;
  };
  for (double t : ticks(ay, 5)) {
    const double v = ay.log ? std::pow(10.0, t) : t;
    const double y = sy(v);
    o << "<line x1=\"" << num(ox + left) << "\" x2=\"" << num(ox + left + pw) << "\" y1=\"" << num(y) << "\" y2=\""
      << num(y) << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << num(ox + left - 5) << "\" y=\"" << num(y + 4)
      << "\" text-anchor=\"end\">" << num(std::abs(v) < 1e-12 ? 0.0 : v) << "</text>\n";
  }
  for (double t : ticks(ax, 6)) {
    const double v = ax.log ? std::pow(10.0, t) : t;
    const double x = sx(v);
    o << "<line x1=\"" << num(x) << "\" x2=\"" << num(x) << "\" y1=\"" << num(oy + top + ph) << "\" y2=\""
      << num(oy + top + ph + 5) << "\" stroke=\"black\"/>\n<text x=\"" << num(x) << "\" y=\"" << num(oy + top + ph + 18)
      << "\" text-anchor=\"middle\">" << num(std::abs(v) < 1e-12 ? 0.0 : v) << "</text>\n";
  }
  o << "<text x=\"" << num(ox + left + pw / 2) << "\" y=\"" << num(oy + top + ph + 38) << "\" text-anchor=\"middle\">"
    << escape(p.x_label) << "</text>\n";
  o << "<text transform=\"translate(" << num(ox + 16) << "," << num(oy + top + ph / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">" << escape(p.y_label) << "</text>\n";
  double legend_y = oy + top + 14;
  for (const XySeries& s : p.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const std::string style = " stroke=\"" + s.color + "\" opacity=\"" + num(s.opacity) + "\"";
    if (!s.y_lo.empty() && s.y_lo.size() == n && s.y_hi.size() == n)
      for (std::size_t i = 0; i < n; ++i)
        if (ax.drawable(s.x[i]) && ay.drawable(s.y_lo[i]) && ay.drawable(s.y_hi[i]))
          o << "<line x1=\"" << num(sx(s.x[i])) << "\" x2=\"" << num(sx(s.x[i])) << "\" y1=\"" << num(sy(s.y_lo[i]))
            << "\" y2=\"" << num(sy(s.y_hi[i])) << "\"" << style << "/>\n";
    if (s.line && n > 1) {
      o << "<polyline fill=\"none\" stroke-width=\"1.5\"" << style << (s.dashed ? " stroke-dasharray=\"5,3\"" : "")
        << " points=\"";
      for (std::size_t i = 0; i < n; ++i)
        if (ax.drawable(s.x[i]) && ay.drawable(s.y[i])) o << num(sx(s.x[i])) << "," << num(sy(s.y[i])) << " ";
      o << "\"/>\n";
    }
    if (s.marker > 0.0)
      for (std::size_t i = 0; i < n; ++i)
        if (ax.drawable(s.x[i]) && ay.drawable(s.y[i]))
          o << "<circle cx=\"" << num(sx(s.x[i])) << "\" cy=\"" << num(sy(s.y[i])) << "\" r=\"" << num(s.marker)
            << "\" fill=\"" << (s.hollow ? "none" : s.color) << "\"" << style << "/>\n";
    if (!s.label.empty()) {
      o << "<text x=\"" << num(ox + left + pw - 6) << "\" y=\"" << num(legend_y) << "\" text-anchor=\"end\" fill=\""
        << s.color << "\">" << escape(s.label) << "</text>\n";
      legend_y += 14;
    }
  }
  for (const std::string& note : p.notes) {
    o << "<text x=\"" << num(ox + left + pw - 6) << "\" y=\"" << num(legend_y) << "\" text-anchor=\"end\" fill=\"#444\">"
      << escape(note) << "</text>\n";
    legend_y += 14;
  }
}

}  // namespace

std::string renderXySvg(const XyFigure& f) {
  const int cols = std::max(1, std::min<int>(f.columns, static_cast<int>(std::max<std::size_t>(1, f.panels.size()))));
  const int rows = (static_cast<int>(f.panels.size()) + cols - 1) / cols;
  const double width = static_cast<double>(cols * f.panel_width);
  const double height = 36.0 + static_cast<double>(std::max(1, rows) * f.panel_height);
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << num(width / 2) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << escape(f.title)
    << "</text>\n";
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const double ox = static_cast<double>(static_cast<int>(i) % cols * f.panel_width);
    const double oy = 36.0 + static_cast<double>(static_cast<int>(i) / cols * f.panel_height);
    panel(o, f.panels[i], ox, oy, f.panel_width, f.panel_height);
  }
  o << "</svg>\n";
  return o.str();
}

void writeXySvg(const XyFigure& figure, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << renderXySvg(figure);
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

}  // namespace rmpwbc::sim

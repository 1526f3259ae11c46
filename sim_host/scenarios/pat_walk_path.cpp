#include "sim_host/scenarios/pat_walk_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sim_host/plot/svg_text.hpp"

namespace rmpwbc::sim {
namespace {

std::string num(double v) { return svg::number(v, 5); }
using svg::escape;
using svg::tickStep;

std::string commandLabel(const WalkSetpoint& s) {
  char b[96];
  std::snprintf(b, sizeof b, "%g s: vx %g vy %g wz %g", s.time, s.vx, s.vy, s.yaw_rate);
  return b;
}

}  // namespace

std::string renderWalkPathSvg(const std::string& title, const std::vector<PathSample>& samples,
                              const std::vector<PathFoothold>& footholds, const WalkProfile& profile) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto extend = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (const PathSample& s : samples) extend(s.x, s.y);
  for (const PathFoothold& f : footholds) extend(f.x, f.y);
  if (!(x1 >= x0)) x0 = -0.5, x1 = 0.5, y0 = -0.5, y1 = 0.5;
  // At least 0.6 m each way, and a margin: stepping in place is not a dot.
  const double pad = 0.08;
  for (double* lo : {&x0, &y0}) *lo -= pad;
  for (double* hi : {&x1, &y1}) *hi += pad;
  auto widen = [](double& lo, double& hi, double least) {
    if (hi - lo < least) {
      const double c = 0.5 * (lo + hi);
      lo = c - 0.5 * least;
      hi = c + 0.5 * least;
    }
  };
  widen(x0, x1, 0.6);
  widen(y0, y1, 0.6);
  const double left = 70, right = 20, top = 60, bottom = 55;
  const double max_w = 900, max_h = 800;
  const double scale = std::min(max_w / (x1 - x0), max_h / (y1 - y0));  // px per m, the same both ways
  const double pw = scale * (x1 - x0), ph = scale * (y1 - y0);
  const double width = left + pw + right, height = top + ph + bottom;
  auto sx = [&](double x) { return left + (x - x0) * scale; };
  auto sy = [&](double y) { return top + ph - (y - y0) * scale; };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << num(width / 2) << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << escape(title)
    << "</text>\n";
  o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  const double step = tickStep(std::max(x1 - x0, y1 - y0), 8);
  for (double t = std::ceil(x0 / step) * step; t <= x1 + 1e-12; t += step) {
    o << "<line x1=\"" << num(sx(t)) << "\" x2=\"" << num(sx(t)) << "\" y1=\"" << num(top) << "\" y2=\""
      << num(top + ph) << "\" stroke=\"#eee\"/>\n<text x=\"" << num(sx(t)) << "\" y=\"" << num(top + ph + 16)
      << "\" text-anchor=\"middle\">" << num(std::abs(t) < 1e-9 ? 0.0 : t) << "</text>\n";
  }
  for (double t = std::ceil(y0 / step) * step; t <= y1 + 1e-12; t += step) {
    o << "<line x1=\"" << num(left) << "\" x2=\"" << num(left + pw) << "\" y1=\"" << num(sy(t)) << "\" y2=\""
      << num(sy(t)) << "\" stroke=\"#eee\"/>\n<text x=\"" << num(left - 6) << "\" y=\"" << num(sy(t) + 4)
      << "\" text-anchor=\"end\">" << num(std::abs(t) < 1e-9 ? 0.0 : t) << "</text>\n";
  }
  o << "<text x=\"" << num(left + pw / 2) << "\" y=\"" << num(top + ph + 36)
    << "\" text-anchor=\"middle\">world x [m] (forward at the start)</text>\n"
    << "<text transform=\"translate(18," << num(top + ph / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">world y [m] (left at the start)</text>\n";

  // Footholds under the path.
  for (const PathFoothold& f : footholds) {
    if (!std::isfinite(f.x) || !std::isfinite(f.y)) continue;
    o << "<circle cx=\"" << num(sx(f.x)) << "\" cy=\"" << num(sy(f.y)) << "\" r=\"3\" fill=\""
      << (f.foot == 0 ? "#2ca02c" : "#d62728") << "\" fill-opacity=\"0.55\""
      << (f.crossed ? " stroke=\"black\" stroke-width=\"1.5\"" : "") << "/>\n";
  }
  // The base's path (every 20 ms at most).
  o << "<polyline fill=\"none\" stroke=\"#000000\" stroke-width=\"1.5\" points=\"";
  double last_t = -1e300;
  for (const PathSample& s : samples) {
    if (s.time - last_t < 0.02 - 1e-9 || !std::isfinite(s.x) || !std::isfinite(s.y)) continue;
    last_t = s.time;
    o << num(sx(s.x)) << "," << num(sy(s.y)) << " ";
  }
  o << "\"/>\n";
  // Heading ticks: every second, a line from the base along its yaw.
  const double tick_len = 0.07;  // m
  double next_tick = samples.empty() ? 0.0 : std::ceil(samples.front().time);
  for (const PathSample& s : samples) {
    if (s.time + 1e-9 < next_tick || !std::isfinite(s.yaw)) continue;
    next_tick += 1.0;
    o << "<line x1=\"" << num(sx(s.x)) << "\" y1=\"" << num(sy(s.y)) << "\" x2=\""
      << num(sx(s.x + tick_len * std::cos(s.yaw))) << "\" y2=\"" << num(sy(s.y + tick_len * std::sin(s.yaw)))
      << "\" stroke=\"#1f77b4\" stroke-width=\"2\"/>\n";
  }
  // Where each command of the course began (a course of one command: only its label in the legend).
  if (profile.size() > 1) {
    std::size_t k = 0;
    std::vector<std::pair<double, double>> labels;  // where labels went: one near another is stacked below it
    for (const WalkSetpoint& w : profile) {
      while (k + 1 < samples.size() && samples[k].time < w.time) ++k;
      if (samples.empty()) break;
      const PathSample& s = samples[k];
      // A label that would run past the frame's right edge goes to the left of its mark.
      const std::string text = commandLabel(w);
      const bool flip = sx(s.x) + 7 + 5.5 * static_cast<double>(text.size()) > left + pw;
      const double px = flip ? sx(s.x) - 7 : sx(s.x) + 7;
      double py = sy(s.y) - 6;
      for (bool moved = true; moved;) {
        moved = false;
        for (const auto& [lx0, ly0] : labels) {
          if (std::abs(px - lx0) < 140 && std::abs(py - ly0) < 11) {
            py = ly0 + 12;
            moved = true;
          }
        }
      }
      labels.emplace_back(px, py);
      o << "<circle cx=\"" << num(sx(s.x)) << "\" cy=\"" << num(sy(s.y))
        << "\" r=\"4.5\" fill=\"none\" stroke=\"#ff7f0e\" stroke-width=\"2\"/>\n<text x=\"" << num(px)
        << "\" y=\"" << num(py) << "\"" << (flip ? " text-anchor=\"end\"" : "")
        << " fill=\"#ff7f0e\" font-size=\"10\">" << escape(text)
        << "</text>\n";
    }
  }
  // Legend above the frame.
  double lx = left;
  const double ly = top - 12;
  auto legend = [&](const std::string& mark, const std::string& label) {
    o << mark;
    o << "<text x=\"" << num(lx + 14) << "\" y=\"" << num(ly + 4) << "\">" << escape(label) << "</text>\n";
    lx += 24 + 6.5 * static_cast<double>(label.size());
  };
  auto dot = [&](const char* color, const char* extra) {
    return "<circle cx=\"" + num(lx + 5) + "\" cy=\"" + num(ly) + "\" r=\"4\" fill=\"" + color +
           "\" fill-opacity=\"0.55\"" + extra + "/>\n";
  };
  legend("<line x1=\"" + num(lx) + "\" x2=\"" + num(lx + 10) + "\" y1=\"" + num(ly) + "\" y2=\"" + num(ly) +
             "\" stroke=\"black\" stroke-width=\"1.5\"/>\n",
         "base path");
  legend("<line x1=\"" + num(lx) + "\" x2=\"" + num(lx + 10) + "\" y1=\"" + num(ly) + "\" y2=\"" + num(ly) +
             "\" stroke=\"#1f77b4\" stroke-width=\"2\"/>\n",
         "heading (every 1 s)");
  legend(dot("#2ca02c", ""), "left foothold");
  legend(dot("#d62728", ""), "right foothold");
  legend(dot("white", " stroke=\"black\" stroke-width=\"1.5\""), "crossing step");
  if (profile.size() > 1) {
    legend("<circle cx=\"" + num(lx + 5) + "\" cy=\"" + num(ly) +
               "\" r=\"4.5\" fill=\"none\" stroke=\"#ff7f0e\" stroke-width=\"2\"/>\n",
           "command change");
  } else if (profile.size() == 1) {
    legend("", "command " + commandLabel(profile.front()));
  }
  o << "</svg>\n";
  return o.str();
}

void writeWalkPathSvg(const std::string& title, const std::vector<PathSample>& samples,
                      const std::vector<PathFoothold>& footholds, const WalkProfile& profile,
                      const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << renderWalkPathSvg(title, samples, footholds, profile);
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

}  // namespace rmpwbc::sim

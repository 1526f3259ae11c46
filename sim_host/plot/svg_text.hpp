// What every SVG writer of the simulator needs: numbers as short text, escaped labels, round axis steps.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace rmpwbc::sim::svg {

// A number as SVG attribute or label text, with `significant` digits (%g).
inline std::string number(double v, int significant = 6) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", significant, v);
  return b;
}

// Text safe inside an SVG element.
inline std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

// Round tick step (1, 2, 5 x 10^k) giving about `n` ticks over the span.
inline double tickStep(double span, int n) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

}  // namespace rmpwbc::sim::svg

// Small statistics used by experiments and summaries.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace whirlbench::harness {

inline double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1); 0 for a single value.
inline double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

inline double max_of(const std::vector<double>& v) {
  double m = -std::numeric_limits<double>::infinity();
  for (double x : v) m = std::max(m, x);
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : m;
}

inline double min_of(const std::vector<double>& v) {
  double m = std::numeric_limits<double>::infinity();
  for (double x : v) m = std::min(m, x);
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : m;
}

// Least-squares slope of log|y| against log x over the points with finite, positive values
// (the observed order of convergence when y is an error and x a step size); NaN with < 2 points.
inline double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    const double ay = std::abs(y[i]);
    if (std::isfinite(ay) && ay > 0.0 && x[i] > 0.0) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(ay));
    }
  }
  if (lx.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double mx = mean(lx), my = mean(ly);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    sxy += (lx[i] - mx) * (ly[i] - my);
    sxx += (lx[i] - mx) * (lx[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

// "T/50" for h/T = 0.02 when 1/(h/T) is an integer, else the number.
inline std::string step_label(double h_over_T) {
  const double n = 1.0 / h_over_T;
  if (std::abs(n - std::round(n)) < 1e-9 * n) return "T/" + std::to_string(std::lround(n));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4gT", h_over_T);
  return buf;
}

}  // namespace whirlbench::harness

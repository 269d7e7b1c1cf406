#pragma once
// Figures over seeds as the benchmarks print them: median and range of the values that
// exist (a negative value means "never reached" and is left out, but counted as a run).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace cairn::testing {

struct SeedSpread {
  double median = 0, min = 0, max = 0;
  std::size_t n = 0;  ///< values that exist
};

inline SeedSpread spreadOf(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return x < 0.0; }), v.end());
  SeedSpread r;
  r.n = v.size();
  if (v.empty()) return r;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  r.median = v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
  r.min = v.front();
  r.max = v.back();
  return r;
}

}  // namespace cairn::testing

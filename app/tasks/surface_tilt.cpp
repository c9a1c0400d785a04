#include "app/tasks/surface_tilt.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/core/error.hpp"

namespace telenano::tasks {

namespace {

// Least squares z = a + b s over the points with keep[i].
bool fit(std::span<const double> s, std::span<const double> z, const std::vector<char>& keep, double& a, double& b) {
  double n = 0, ms = 0, mz = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (keep[i]) n += 1, ms += s[i], mz += z[i];
  if (n < 2) return false;
  ms /= n, mz /= n;
  double sss = 0, ssz = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (keep[i]) sss += (s[i] - ms) * (s[i] - ms), ssz += (s[i] - ms) * (z[i] - mz);
  if (!(sss > 0)) return false;
  b = ssz / sss;
  a = mz - b * ms;
  return true;
}

}  // namespace

LineFit fit_scan_line(std::span<const double> s, std::span<const double> z, double reject_sigma) {
  if (s.size() != z.size()) throw InputError("scan line: positions and heights differ in length");
  if (s.size() < 3) throw InputError("scan line: at least 3 points are needed");
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!std::isfinite(s[i]) || !std::isfinite(z[i])) throw InputError("scan line: a point is not finite");
  std::vector<char> keep(s.size(), 1);
  double a = 0, b = 0;
  if (!fit(s, z, keep, a, b)) throw InputError("scan line: the positions do not spread");
  // Trim outliers: robust sigma from the median absolute residual.
  for (int pass = 0; pass < 20 && reject_sigma > 0; ++pass) {
    std::vector<double> abs_r;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (keep[i]) abs_r.push_back(std::abs(z[i] - a - b * s[i]));
    std::nth_element(abs_r.begin(), abs_r.begin() + abs_r.size() / 2, abs_r.end());
    const double sigma = 1.4826 * abs_r[abs_r.size() / 2];
    const double limit = std::max(reject_sigma * sigma, 1e-15);
    bool changed = false;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (keep[i] && std::abs(z[i] - a - b * s[i]) > limit) keep[i] = 0, changed = true;
    if (!changed) break;
    if (!fit(s, z, keep, a, b)) throw InputError("scan line: too many points rejected as outliers");
  }
  LineFit out;
  out.slope = b;
  out.intercept_m = a;
  double sum2 = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!keep[i]) {
      ++out.rejected;
      continue;
    }
    const double r = z[i] - a - b * s[i];
    sum2 += r * r;
    out.max_residual_m = std::max(out.max_residual_m, std::abs(r));
    ++out.used;
  }
  out.rms_residual_m = std::sqrt(sum2 / double(out.used));
  return out;
}

double SurfaceTilt::height_change_m(double dx_m, double dy_m) const {
  return std::tan(phi_x_rad) * dx_m + std::tan(phi_y_rad) * dy_m;
}

SurfaceTilt calibrate_surface_tilt(std::span<const double> x_m, std::span<const double> zx_m,
                                   std::span<const double> y_m, std::span<const double> zy_m, double reject_sigma) {
  SurfaceTilt t;
  t.x_line = fit_scan_line(x_m, zx_m, reject_sigma);
  t.y_line = fit_scan_line(y_m, zy_m, reject_sigma);
  t.phi_x_rad = std::atan(t.x_line.slope);
  t.phi_y_rad = std::atan(t.y_line.slope);
  return t;
}

}  // namespace telenano::tasks

#include "physics/probe/deflection_electronics.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "physics/core/error.hpp"

namespace telenano::physics {

double true_scale_m_per_V(const DeflectionElectronicsParams& p) {
  // V = G2 (G1 (s ζ + b) + V_off)  ⇒  dζ/dV = 1 / (G1 G2 s).
  return 1.0 / (p.gain_first * p.gain_second * p.bridge_sensitivity_V_per_m);
}

double bridge_output_V(const DeflectionElectronicsParams& p, double deflection_m) {
  return p.bridge_sensitivity_V_per_m * deflection_m + p.bridge_offset_V;
}

DeflectionReading read_deflection(const DeflectionElectronicsParams& p, double deflection_m, double noise_V) {
  // Eq. 3.2 forward: the two amplifier stages with the offset between them.
  const double unclipped = p.gain_second * (p.gain_first * bridge_output_V(p, deflection_m) + p.offset_V) + noise_V;
  DeflectionReading r;
  r.saturated = !(std::abs(unclipped) <= p.saturation_V);  // NaN counts as saturated
  r.output_V = std::isnan(unclipped) ? p.saturation_V : std::clamp(unclipped, -p.saturation_V, p.saturation_V);
  return r;
}

ScaleCalibration calibrate_scale(std::span<const double> z, std::span<const double> v,
                                 const ScaleCalibrationOptions& o) {
  if (z.size() != v.size()) throw InputError("calibrate_scale: stage and output lists differ in length");
  const std::size_t n = z.size();
  if (n < 10) throw InputError("calibrate_scale: need at least 10 points, got " + std::to_string(n));

  // Free baseline: median of the first points (before any interaction).
  const std::size_t nb = std::max<std::size_t>(3, static_cast<std::size_t>(o.baseline_fraction * n));
  std::vector<double> head(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(nb));
  std::nth_element(head.begin(), head.begin() + static_cast<std::ptrdiff_t>(nb / 2), head.end());
  const double zero = head[nb / 2];

  // The largest unsaturated excursion sets the fit window.
  ScaleCalibration c;
  c.zero_V = zero;
  // Only excursions on the side of the largest one count (the repulsive,
  // contact side): the adhesion dip of the retract branch lies on the other.
  double max_excursion = 0.0, side = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(v[i]) >= o.saturation_V) {
      ++c.points_saturated;
      continue;
    }
    if (std::abs(v[i] - zero) > max_excursion) {
      max_excursion = std::abs(v[i] - zero);
      side = v[i] >= zero ? 1.0 : -1.0;
    }
  }
  const auto in_window = [&](double vi) {
    if (std::abs(vi) >= o.saturation_V) return false;
    const double e = side * (vi - zero);
    return e >= o.contact_threshold_V && e >= o.fit_low * max_excursion && e <= o.fit_high * max_excursion;
  };
  if (max_excursion < o.contact_threshold_V)
    throw InputError("calibrate_scale: no contact part found (largest excursion " + std::to_string(max_excursion) +
                     " V below the threshold " + std::to_string(o.contact_threshold_V) + " V)");

  // Least-squares line V = a + b z (or z = a + s V) over the window [fit_low, fit_high].
  const bool inverse = o.regress_z_on_V;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in_window(v[i])) continue;
    const double x = inverse ? v[i] : z[i], y = inverse ? z[i] : v[i];
    sx += x, sy += y, sxx += x * x, sxy += x * y;
    ++m;
  }
  if (m < 3) throw InputError("calibrate_scale: only " + std::to_string(m) + " contact points in the fit window");
  const double mx = sx / m, my = sy / m;
  const double var_x = sxx / m - mx * mx;
  if (!(var_x > 0)) throw InputError("calibrate_scale: the contact points do not span any stage travel");
  const double b = (sxy / m - mx * my) / var_x;
  const double intercept = my - b * mx;
  double ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in_window(v[i])) continue;
    const double x = inverse ? v[i] : z[i], y = inverse ? z[i] : v[i];
    const double r = y - (intercept + b * x);
    ss += r * r;
  }
  const double rms = std::sqrt(ss / m);
  const double b_sigma = m > 2 ? std::sqrt(ss / double(m - 2) / (var_x * m)) : 0.0;
  c.slope_V_per_m = inverse ? 1.0 / b : b;
  c.scale_m_per_V = inverse ? std::abs(b) : 1.0 / std::abs(b);
  c.scale_sigma_m_per_V = inverse ? b_sigma : b_sigma / (b * b);
  c.rms_residual_V = rms;
  c.points_used = m;
  return c;
}

}  // namespace telenano::physics

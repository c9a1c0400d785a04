// Tribology from the normal deflection (physics/tribology/tribology.hpp).
#include "physics/tribology/tribology.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/core/error.hpp"
#include "physics/pushing/push_simulator.hpp"

namespace telenano::physics {

namespace {

constexpr double pi = std::numbers::pi;

// Centred moving average (the window shrinks at the ends).
std::vector<double> smooth(const std::vector<double>& z, std::size_t w) {
  const std::size_t n = z.size();
  if (w <= 1 || n < 3) return z;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + z[i];
  std::vector<double> out(n);
  const std::size_t h = w / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= h ? i - h : 0, hi = std::min(n, i + h + 1);
    out[i] = (prefix[hi] - prefix[lo]) / double(hi - lo);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

std::size_t auto_window(const std::vector<double>& z, double noise) {
  double lo = z.empty() ? 0 : z[0], hi = lo;
  for (double v : z) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(noise > 1e-3 * (hi - lo))) return 1;
  std::size_t w = std::clamp<std::size_t>(z.size() / 300, 3, 51);
  return w | 1;
}

// Least-squares fit of a + b t + c cos(w t) + d sin(w t) (w = 0: a + b t);
// returns the residual sum of squares.
double fit_rss(const std::vector<double>& t, const std::vector<double>& y, double w) {
  const int k = w > 0 ? 4 : 2;
  double ata[4][4] = {}, aty[4] = {};
  const double t0 = t.front(), span = std::max(t.back() - t.front(), 1e-300);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double tt = (t[i] - t0) / span;  // scaled for conditioning
    const double f[4] = {1.0, tt, w > 0 ? std::cos(w * (t[i] - t0)) : 0.0, w > 0 ? std::sin(w * (t[i] - t0)) : 0.0};
    for (int r = 0; r < k; ++r) {
      aty[r] += f[r] * y[i];
      for (int c = 0; c < k; ++c) ata[r][c] += f[r] * f[c];
    }
  }
  // Solve by Gaussian elimination (k <= 4, symmetric positive).
  double sol[4] = {};
  for (int c = 0; c < k; ++c) {
    int p = c;
    for (int r = c + 1; r < k; ++r)
      if (std::abs(ata[r][c]) > std::abs(ata[p][c])) p = r;
    if (!(std::abs(ata[p][c]) > 0)) return 1e300;
    for (int j = 0; j < k; ++j) std::swap(ata[p][j], ata[c][j]);
    std::swap(aty[p], aty[c]);
    for (int r = c + 1; r < k; ++r) {
      const double f = ata[r][c] / ata[c][c];
      for (int j = c; j < k; ++j) ata[r][j] -= f * ata[c][j];
      aty[r] -= f * aty[c];
    }
  }
  for (int r = k - 1; r >= 0; --r) {
    double v = aty[r];
    for (int j = r + 1; j < k; ++j) v -= ata[r][j] * sol[j];
    sol[r] = v / ata[r][r];
  }
  double rss = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double tt = (t[i] - t0) / span;
    double m = sol[0] + sol[1] * tt;
    if (w > 0) m += sol[2] * std::cos(w * (t[i] - t0)) + sol[3] * std::sin(w * (t[i] - t0));
    rss += (y[i] - m) * (y[i] - m);
  }
  return rss;
}

}  // namespace

double trace_noise_m(const std::vector<double>& z) {
  // Second differences cancel a straight trend; their median is blind to
  // the rare jumps of a saw-tooth. Var(z[i+1] - 2 z[i] + z[i-1]) = 6 sigma^2.
  if (z.size() < 3) return 0.0;
  std::vector<double> d(z.size() - 2);
  for (std::size_t i = 1; i + 1 < z.size(); ++i) d[i - 1] = std::abs(z[i + 1] - 2 * z[i] + z[i - 1]);
  return median(std::move(d)) / (0.6745 * std::sqrt(6.0));
}

std::vector<ShearPeak> detect_shear_peaks(const DeflectionTrace& trace, const PeakOptions& o) {
  std::vector<ShearPeak> peaks;
  const std::vector<double>& z = trace.zeta_z_m;
  const std::size_t n = z.size();
  if (n < 3) return peaks;
  const double noise = trace_noise_m(z);
  const std::size_t w = o.smooth_window > 0 ? o.smooth_window : auto_window(z, noise);
  const std::vector<double> zs = smooth(z, w);
  double base = 0;
  const std::size_t nb = std::min(n, std::max<std::size_t>(w, 1));
  for (std::size_t i = 0; i < nb; ++i) base += zs[i];
  base /= double(nb);
  std::size_t far = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(zs[i] - base) > std::abs(zs[far] - base)) far = i;
  const double polarity = zs[far] >= base ? 1.0 : -1.0;
  std::vector<double> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = polarity * (zs[i] - base);
  const double range = p[far];
  if (!(range > 0)) return peaks;
  const double threshold = std::max(o.min_drop_fraction * range, o.noise_factor * noise / std::sqrt(double(w)));
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!(p[i] >= p[i - 1] && p[i] > p[i + 1])) continue;
    // The release: the fall after the peak, until the trace is higher again
    // (its drop, the right-hand prominence) ...
    double low = p[i];
    for (std::size_t j = i + 1; j < n && p[j] <= p[i]; ++j) low = std::min(low, p[j]);
    const double drop = p[i] - low;
    if (drop < threshold) continue;
    // ... which ends where the trace first climbs back by the threshold.
    double run_low = p[i];
    std::size_t low_at = i;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (p[j] < run_low) run_low = p[j], low_at = j;
      if (p[j] > run_low + threshold || p[j] > p[i]) break;
    }
    ShearPeak pk;
    pk.index = i;
    pk.t_s = trace.t_s[i];
    pk.zeta_z_m = zs[i];
    pk.deflection_m = p[i];
    if (w > 1 && i >= 4 * w) {
      // Smoothing rounds a loading peak off; a line through the raw loading
      // ramp just before it, read at the peak, does not.
      const std::size_t lo = i - 4 * w;
      double st = 0, sz = 0, stt = 0, stz = 0;
      const double n_fit = double(i - lo + 1);
      for (std::size_t j = lo; j <= i; ++j) {
        const double tj = double(j) - double(i), zj = polarity * (z[j] - base);
        st += tj, sz += zj, stt += tj * tj, stz += tj * zj;
      }
      const double den = n_fit * stt - st * st;
      if (den > 0) {
        const double slope = (n_fit * stz - st * sz) / den;
        const double at_peak = (sz - slope * st) / n_fit;  // the line at tj = 0
        if (slope > 0) pk.deflection_m = std::max(p[i], at_peak);
      }
    }
    pk.drop_m = drop;
    pk.release_index = low_at;
    peaks.push_back(pk);
  }
  return peaks;
}

TribologyEstimate estimate_from_peak(const PushModel& m, double zeta_star, TipFrictionRatio ratio) {
  TribologyEstimate e;
  e.zeta_z_star_m = std::abs(zeta_star);
  const double b = m.contact_angle_rad;
  e.tip_friction_ratio = ratio == TipFrictionRatio::torque_balance ? torque_balance_ratio(b) : m.tip.mu_static;
  const double r = e.tip_friction_ratio;
  // Eq. 7.21 from the model's compliance: zeta_z per newton of F_ta.
  const Vec2 f = m.contact_normal + r * m.contact_tangent;
  const double per_newton = m.frame.normal_axis.dot(m.frame.compliance_m_per_N * Vec3(f.x(), 0.0, f.y()));
  if (!(std::abs(per_newton) > 0)) throw InputError("tribology: the deflection does not see the tip force");
  e.c_zeta_N_per_m = 1.0 / std::abs(per_newton);
  e.tip_normal_N = e.c_zeta_N_per_m * e.zeta_z_star_m;
  e.shear_force_N = e.tip_normal_N * (std::cos(b) - r * std::sin(b));
  e.mu_s = e.shear_force_N / (m.substrate.adhesion_N + e.tip_normal_N * (std::sin(b) + r * std::cos(b)));
  e.contact_radius_m = e.shear_force_N > 0 ? std::sqrt(e.shear_force_N / (pi * m.shear_strength_Pa)) : 0.0;
  return e;
}

LoadingCurve loading_curve(const PushModel& model, double zeta_max) {
  LoadingCurve c;
  PushModel m = model;
  m.substrate.mu_static = m.substrate.mu_kinetic = 1e3;  // never slips
  PushState s = initial_push_state(m);
  const double v = m.speed_m_per_s > 0 ? m.speed_m_per_s : 1e-6;
  double step = m.length_scale_m / 4.0;
  for (int i = 0; i < 20000; ++i) {
    const PushSample o = observe(m, s);
    c.zeta_z_m.push_back(std::abs(o.zeta_z_m));
    c.shear_force_N.push_back(o.forces.substrate_friction_N);
    c.substrate_load_N.push_back(o.forces.substrate_load_N);
    c.tip_normal_N.push_back(o.forces.tip_normal_N);
    if (std::abs(o.zeta_z_m) > zeta_max || s.faults > 0) break;
    step_push(m, s, step / v, v);
    step = std::min(step * 1.2, 5e-9);
  }
  return c;
}

ModelEstimate estimate_on_curve(const PushModel& m, const LoadingCurve& c, double zeta_star) {
  ModelEstimate e;
  const double z = std::abs(zeta_star);
  for (std::size_t i = 1; i < c.zeta_z_m.size(); ++i) {
    const double z0 = c.zeta_z_m[i - 1], z1 = c.zeta_z_m[i];
    if (!((z0 <= z && z <= z1) || (z1 <= z && z <= z0)) || z0 == z1) continue;
    const double f = (z - z0) / (z1 - z0);
    auto lerp = [&](const std::vector<double>& v) { return v[i - 1] + f * (v[i] - v[i - 1]); };
    e.valid = true;
    e.shear_force_N = std::abs(lerp(c.shear_force_N));
    e.substrate_load_N = lerp(c.substrate_load_N);
    e.tip_normal_N = lerp(c.tip_normal_N);
    e.mu_s = e.substrate_load_N > 0 ? e.shear_force_N / e.substrate_load_N : 0.0;
    e.contact_radius_m = std::sqrt(e.shear_force_N / (pi * m.shear_strength_Pa));
    break;
  }
  return e;
}

TraceClassification classify_trace(const DeflectionTrace& tr) {
  TraceClassification c;
  const std::size_t n0 = tr.zeta_z_m.size();
  if (n0 < 16) {
    c.reason = "too few samples after the shear point to see a shape";
    return c;
  }
  // Decimate to <= 4096 samples (block means) for the periodogram.
  const std::size_t block = (n0 + 4095) / 4096;
  std::vector<double> t, y;
  for (std::size_t i = 0; i + block <= n0; i += block) {
    double ts = 0, zs = 0;
    for (std::size_t j = 0; j < block; ++j) ts += tr.t_s[i + j], zs += tr.zeta_z_m[i + j];
    t.push_back(ts / double(block));
    y.push_back(zs / double(block));
  }
  const std::size_t n = y.size();
  TraceFeatures& f = c.features;
  f.noise_m = trace_noise_m(y);
  const std::size_t w = auto_window(y, f.noise_m);
  const std::vector<double> ys = smooth(y, w);
  double mean = 0;
  for (double v : ys) mean += v;
  f.level_m = mean / double(n);
  const double rss_line = fit_rss(t, ys, 0.0);
  f.residual_rms_m = std::sqrt(rss_line / double(n));
  const double noise_smoothed = f.noise_m / std::sqrt(double(w));
  if (f.residual_rms_m <= std::max(3.0 * noise_smoothed, 2e-3 * std::abs(f.level_m))) {
    c.behaviour = "sliding";
    c.reason = "the trace after the shear point is a straight line within the noise";
    return c;
  }
  // Dominant period: periodogram of the detrended trace, at least 2 cycles.
  const double span = t.back() - t.front();
  std::vector<double> r(n);
  {
    // Detrend by the straight line (refit cheaply: least squares a + b t).
    double st = 0, sy = 0, stt = 0, sty = 0;
    for (std::size_t i = 0; i < n; ++i) st += t[i], sy += ys[i], stt += t[i] * t[i], sty += t[i] * ys[i];
    const double den = double(n) * stt - st * st;
    const double bb = den != 0 ? (double(n) * sty - st * sy) / den : 0.0, aa = (sy - bb * st) / double(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = ys[i] - (aa + bb * t[i]);
  }
  double best_power = -1, best_k = 0;
  for (std::size_t k = 2; k <= n / 2; ++k) {
    double re = 0, im = 0;
    const double wk = 2 * pi * double(k) / span;
    for (std::size_t i = 0; i < n; ++i) {
      const double ph = wk * (t[i] - t.front());
      re += r[i] * std::cos(ph);
      im += r[i] * std::sin(ph);
    }
    const double power = re * re + im * im;
    if (power > best_power) best_power = power, best_k = double(k);
  }
  // Refine the frequency by the best sinusoid fit around the peak.
  double best_rss = 1e300, best_w = 2 * pi * best_k / span;
  for (int s = -20; s <= 20; ++s) {
    const double kk = best_k + 0.05 * s;
    if (kk < 1.5) continue;
    const double wk = 2 * pi * kk / span;
    const double rss = fit_rss(t, ys, wk);
    if (rss < best_rss) best_rss = rss, best_w = wk;
  }
  f.period_s = 2 * pi / best_w;
  f.sine_r2 = rss_line > 0 ? 1.0 - best_rss / rss_line : 0.0;
  if (f.sine_r2 < 0.3) {
    // No single period. An irregular saw-tooth (stick-slip whose slips
    // release by different amounts) still shows its fast releases: falls of
    // the noise-smoothed trace, within one smoothing window, of more than
    // half the range the line left. Three or more of them are stick-slip.
    double lo = r.front(), hi = r.front();
    for (double v : r) lo = std::min(lo, v), hi = std::max(hi, v);
    int releases = 0;
    for (std::size_t i = 0; i + w < n; ++i)
      if (ys[i] - ys[i + w] > 0.5 * (hi - lo)) ++releases, i += w;
    if (releases >= 3) {
      c.behaviour = "stick-slip";
      c.reason = "irregular saw-tooth: fast releases of half the trace's range, no single period";
      return c;
    }
    c.behaviour = "sliding";
    c.reason = "no coherent oscillation: the wiggle left after the straight line is not periodic";
    return c;
  }
  // Rising fraction over whole periods, on a trace smoothed over 1/8 period.
  const double dt = span / double(n - 1);
  const std::size_t w2 = std::max<std::size_t>(1, std::size_t(f.period_s / dt / 8.0)) | 1;
  const std::vector<double> yy = smooth(y, std::max(w, w2));
  std::size_t rising = 0, moving = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double d = yy[i] - yy[i - 1];
    if (d == 0) continue;
    ++moving;
    if (d > 0) ++rising;
  }
  f.rise_fraction = moving ? double(rising) / double(moving) : 0.5;
  const double asymmetry = std::abs(2.0 * f.rise_fraction - 1.0);
  if (f.sine_r2 < 0.8 || asymmetry > 0.4) {
    c.behaviour = "stick-slip";
    c.reason = "saw-tooth: slow loading and fast release, a sinusoid explains only part of it";
  } else {
    c.behaviour = "rolling";
    c.reason = "sinusoid: symmetric and explained by one frequency";
  }
  return c;
}

TribologyResult analyse_trace(const PushModel& m, const DeflectionTrace& tr, TipFrictionRatio ratio,
                              const PeakOptions& o) {
  if (tr.t_s.size() != tr.zeta_z_m.size()) throw InputError("tribology: t_s and zeta_z_m differ in length");
  TribologyResult r;
  r.peaks = detect_shear_peaks(tr, o);
  const std::vector<double>& z = tr.zeta_z_m;
  std::size_t start = 0;
  if (!r.peaks.empty()) {
    r.has_peak = true;
    r.estimate = estimate_from_peak(m, r.peaks.front().deflection_m, ratio);
    const LoadingCurve curve = loading_curve(m, 1.5 * r.peaks.front().deflection_m);
    r.model_estimate = estimate_on_curve(m, curve, r.peaks.front().deflection_m);
    start = r.peaks.front().release_index;  // the trace after the release of the first peak
  } else if (!z.empty()) {
    // No shearing peak (a smooth onset): what follows the loading, from
    // where the deflection first reaches 90 % of its late median.
    std::vector<double> late(z.begin() + long(z.size() / 2), z.end());
    std::nth_element(late.begin(), late.begin() + long(late.size() / 2), late.end());
    const double target = 0.9 * (late[late.size() / 2] - z.front());
    while (start + 1 < z.size() && std::abs(z[start] - z.front()) < std::abs(target)) ++start;
  }
  DeflectionTrace after;
  after.t_s.assign(tr.t_s.begin() + long(start), tr.t_s.end());
  after.zeta_z_m.assign(z.begin() + long(start), z.end());
  r.classification = classify_trace(after);
  return r;
}

}  // namespace telenano::physics

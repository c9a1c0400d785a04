#include "haptics/calibration/thermal_spectrum.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <unsupported/Eigen/FFT>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::calibration {

namespace {
std::string fmt(double x) { return json::format_number(x); }
}  // namespace

Spectrum welch_psd(const std::vector<double>& x, double dt_s, std::size_t n) {
  if ((n & (n - 1)) != 0 || n < 16) throw InputError("welch_psd: the segment must be a power of two >= 16");
  if (x.size() < 2 * n) throw InputError("welch_psd: " + std::to_string(x.size()) + " samples, need at least " + std::to_string(2 * n));
  std::vector<double> window(n);
  double w2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * double(i) / double(n));
    w2 += window[i] * window[i];
  }
  Eigen::FFT<double> fft;
  std::vector<double> seg(n);
  std::vector<std::complex<double>> out;
  Spectrum s;
  s.bin_Hz = 1.0 / (dt_s * double(n));
  s.psd.assign(n / 2 + 1, 0.0);
  for (std::size_t start = 0; start + n <= x.size(); start += n / 2) {
    double mean = 0;
    for (std::size_t i = 0; i < n; ++i) mean += x[start + i];
    mean /= double(n);
    for (std::size_t i = 0; i < n; ++i) seg[i] = (x[start + i] - mean) * window[i];
    fft.fwd(out, seg);
    for (std::size_t k = 0; k <= n / 2; ++k) s.psd[k] += std::norm(out[k]);
    ++s.segments;
  }
  // One-sided density: 2 |X|² dt / Σw² (DC and Nyquist once).
  for (std::size_t k = 0; k <= n / 2; ++k) {
    s.psd[k] *= (k == 0 || k == n / 2 ? 1.0 : 2.0) * dt_s / w2 / double(s.segments);
    s.frequency_Hz.push_back(double(k) * s.bin_Hz);
  }
  return s;
}

ResonanceFit fit_resonance(const Spectrum& s, double f_guess, double f_min, double band_widths, double min_band_Hz) {
  const std::size_t nb = s.psd.size();
  if (nb < 16) throw InputError("fit_resonance: the spectrum is too short");
  // The peak: the largest bin above f_min (and near the guess, if given),
  // after a 5-bin running median to ignore single noisy bins.
  std::vector<double> smooth(nb, 0.0);
  for (std::size_t k = 2; k + 2 < nb; ++k) {
    double w[5] = {s.psd[k - 2], s.psd[k - 1], s.psd[k], s.psd[k + 1], s.psd[k + 2]};
    std::nth_element(w, w + 2, w + 5);
    smooth[k] = w[2];
  }
  std::size_t peak = 0;
  double best = 0;
  for (std::size_t k = 3; k + 3 < nb; ++k) {
    const double f = s.frequency_Hz[k];
    if (f < f_min) continue;
    if (f_guess > 0 && std::abs(f - f_guess) > 0.5 * f_guess) continue;
    if (smooth[k] > best) best = smooth[k], peak = k;
  }
  if (peak == 0) throw InputError("fit_resonance: no peak in the spectrum above " + fmt(f_min) + " Hz");
  // The floor: the median over the upper half of the spectrum away from the peak.
  std::vector<double> far;
  for (std::size_t k = 3; k + 3 < nb; ++k)
    if (std::abs(double(k) - double(peak)) > 0.25 * double(nb)) far.push_back(smooth[k]);
  if (far.empty()) far.assign(smooth.begin() + 3, smooth.end() - 3);
  std::nth_element(far.begin(), far.begin() + std::ptrdiff_t(far.size() / 2), far.end());
  const double floor0 = std::max(far[far.size() / 2], 1e-300);
  // Welch's bins scatter by about 1/sqrt(segments): a peak must stand six of that above the floor.
  const double stand_out = 1.0 + std::max(0.1, 6.0 / std::sqrt(double(std::max<std::size_t>(1, s.segments))));
  if (best < stand_out * floor0)
    throw InputError("fit_resonance: no resonance stands out of the noise floor (peak " + fmt(best) + ", floor " +
                     fmt(floor0) + " per Hz at " + fmt(s.frequency_Hz[peak]) + " Hz)");
  // Width from the half-height points above the floor.
  const double half = floor0 + 0.5 * (best - floor0);
  std::size_t lo = peak, hi = peak;
  while (lo > 1 && smooth[lo] > half) --lo;
  while (hi + 2 < nb && smooth[hi] > half) ++hi;
  const double f0_0 = s.frequency_Hz[peak];
  const double fwhm = std::max(double(hi - lo), 2.0) * s.bin_Hz;
  const double Q0 = std::max(0.5, f0_0 / fwhm);
  // At resonance P = a Q² / f0⁴ + b: a from the peak's height.
  const double a0 = (best - floor0) * std::pow(f0_0, 4) / (Q0 * Q0);

  ResonanceFit r;
  const double band = std::max(band_widths * fwhm, min_band_Hz);
  r.band_lo_Hz = std::max(s.frequency_Hz[1], f0_0 - band);
  r.band_hi_Hz = std::min(s.frequency_Hz[nb - 2], f0_0 + band);
  std::vector<std::size_t> bins;
  for (std::size_t k = 1; k + 1 < nb; ++k)
    if (s.frequency_Hz[k] >= r.band_lo_Hz && s.frequency_Hz[k] <= r.band_hi_Hz) bins.push_back(k);
  if (bins.size() < 8) throw InputError("fit_resonance: only " + std::to_string(bins.size()) + " bins in the fit band");

  // Parameters p = (ln a, f0, ln Q, ln b); residuals (P_k - M_k) / (M_k / sqrt(segments)).
  Eigen::Vector4d p(std::log(a0), f0_0, std::log(Q0), std::log(floor0));
  const double rs = std::sqrt(double(std::max<std::size_t>(1, s.segments)));
  const auto model = [](const Eigen::Vector4d& q, double f) {
    const double a = std::exp(q[0]), f0 = q[1], Q = std::exp(q[2]), b = std::exp(q[3]);
    const double d = (f * f - f0 * f0), e = f * f0 / Q;
    return a / (d * d + e * e) + b;
  };
  const auto cost = [&](const Eigen::Vector4d& q) {
    double c = 0;
    for (std::size_t k : bins) {
      const double m = model(q, s.frequency_Hz[k]);
      const double res = (s.psd[k] - m) / m * rs;
      c += res * res;
    }
    return c;
  };
  double lambda = 1e-3, c = cost(p);
  Eigen::Matrix4d JtJ;
  for (int it = 0; it < 200; ++it) {
    r.iterations = it + 1;
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    for (std::size_t k : bins) {
      const double f = s.frequency_Hz[k];
      const double m = model(p, f);
      Eigen::Vector4d J;
      for (int j = 0; j < 4; ++j) {
        Eigen::Vector4d q = p;
        const double h = j == 1 ? 1e-6 * p[1] : 1e-6;
        q[j] += h;
        J[j] = (model(q, f) - m) / h;
      }
      // d/dp of (P - M)/M * rs = -P/M^2 J * rs
      const Eigen::Vector4d Jr = -s.psd[k] / (m * m) * rs * J;
      const double res = (s.psd[k] - m) / m * rs;
      A += Jr * Jr.transpose();
      g += Jr * res;
    }
    JtJ = A;
    Eigen::Matrix4d D = A;
    for (int j = 0; j < 4; ++j) D(j, j) *= 1 + lambda;
    const Eigen::Vector4d step = D.ldlt().solve(-g);
    const Eigen::Vector4d trial = p + step;
    const double ct = trial[1] > 0 && std::isfinite(trial.sum()) ? cost(trial) : 1e300;
    if (ct < c) {
      const bool done = c - ct < 1e-10 * c;
      p = trial, c = ct, lambda = std::max(1e-9, lambda / 5);
      if (done) break;
    } else {
      lambda *= 10;
      if (lambda > 1e12) break;
    }
  }
  r.amplitude = std::exp(p[0]);
  r.f0_Hz = p[1];
  r.quality_factor = std::exp(p[2]);
  r.floor = std::exp(p[3]);
  r.chi2_per_dof = c / double(bins.size() - 4);
  if (!(r.f0_Hz > r.band_lo_Hz && r.f0_Hz < r.band_hi_Hz) || !std::isfinite(r.amplitude))
    throw InputError("fit_resonance: the fit left its band (f0 = " + fmt(r.f0_Hz) + " Hz)");
  // Area of the mode term and its uncertainty from the covariance (scaled
  // by the fit's chi2 when the spread is larger than Welch's).
  r.mode_variance = r.amplitude * std::numbers::pi * r.quality_factor / (2 * std::pow(r.f0_Hz, 3));
  const Eigen::Matrix4d cov = JtJ.inverse() * std::max(1.0, r.chi2_per_dof);
  Eigen::Vector4d grad(r.mode_variance, -3 * r.mode_variance / r.f0_Hz, r.mode_variance, 0.0);  // d area / d(ln a, f0, ln Q, ln b)
  r.mode_variance_sigma = std::sqrt(std::max(0.0, grad.dot(cov * grad)));
  if (!(r.mode_variance > 4 * r.mode_variance_sigma))
    throw InputError("fit_resonance: the fitted resonance at " + fmt(r.f0_Hz) + " Hz is not significant (its area " +
                     fmt(r.mode_variance) + " +- " + fmt(r.mode_variance_sigma) + ")");
  return r;
}

}  // namespace telenano::calibration

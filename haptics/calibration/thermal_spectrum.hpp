// The thermal-noise spectrum of a free cantilever and its first resonance
// (Hutter & Bechhoefer 1993, Rev. Sci. Instrum. 64:1868): the one-sided power
// spectral density of the deflection signal by Welch's method (Hann window,
// half-overlapping segments), and a least-squares fit of a damped harmonic
// oscillator over a white floor,
//     P(f) = a / ((f² − f0²)² + (f f0 / Q)²) + b,
// whose mode term integrates to a π Q / (2 f0³): the first mode's share of
// the signal's variance, without the floor (the electronics' noise).
// The fit weighs each bin by its expected spread (Welch: P/√segments), by
// Levenberg–Marquardt in (ln a, f0, ln Q, ln b); the covariance of the
// parameters gives the area's uncertainty.
#pragma once

#include <cstddef>
#include <vector>

namespace telenano::calibration {

struct Spectrum {
  double bin_Hz = 0;              // frequency step
  std::vector<double> frequency_Hz;
  std::vector<double> psd;        // one-sided, (signal unit)²/Hz
  std::size_t segments = 0;       // averaged
};

// Welch PSD of `signal` sampled at dt_s with segments of `segment` samples
// (a power of two). telenano::InputError for too short a signal.
Spectrum welch_psd(const std::vector<double>& signal, double dt_s, std::size_t segment = 4096);

struct ResonanceFit {
  double f0_Hz = 0, quality_factor = 0;
  double amplitude = 0;           // a
  double floor = 0;               // b, (unit)²/Hz
  double mode_variance = 0;       // a π Q / (2 f0³), (unit)²
  double mode_variance_sigma = 0; // its standard uncertainty
  double band_lo_Hz = 0, band_hi_Hz = 0;
  double chi2_per_dof = 0;
  int iterations = 0;
};

// Fits the strongest peak above `f_min_Hz` (or the one nearest `f_guess_Hz`
// when > 0) over a band of ±`band_widths` of its estimated width (at least
// ±`min_band_Hz`). telenano::InputError when no peak stands out or the fit
// does not converge.
ResonanceFit fit_resonance(const Spectrum& s, double f_guess_Hz = 0, double f_min_Hz = 0, double band_widths = 12,
                           double min_band_Hz = 0);

}  // namespace telenano::calibration

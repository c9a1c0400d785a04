// Deflection electronics of the piezoresistive cantilever (Sec. 3.1,
// Fig. 3.3): a Wheatstone bridge whose output V_out follows the deflection,
// two amplifier stages G1, G2 with an offset V_off between them, and the
// calibrated scale S that turns the amplified volts into metres (Eq. 3.2):
//     ζ = S · G2 · (G1 · V_out + V_off).
// The amplifier output V = G2 (G1 V_out + V_off) saturates at ±10 V
// (Sec. 7.5.4); a saturated reading is flagged, never silently used.
// S is calibrated from the contact slope of a force curve on a hard surface
// (Fig. 3.5): there the deflection follows the stage one to one, so the
// slope dV/dz is 1/S.
#pragma once

#include <cstddef>
#include <span>

namespace telenano::physics {

struct DeflectionElectronicsParams {
  double gain_first = 100.0;   // G1 (Eq. 3.2)
  double gain_second = 100.0;  // G2 (Eq. 3.2)
  double offset_V = 0.0;       // V_off, added after G1 to null the bridge offset
  // Bridge: V_out = bridge_sensitivity · ζ + bridge_offset (piezoresistive
  // cantilevers give of the order of µV per nm with a few volts of bridge
  // supply). The default makes S = 0.033 µm/V with G1 = G2 = 100 (Sec. 6.7.1).
  double bridge_sensitivity_V_per_m = 1.0 / (0.033e-6 * 100.0 * 100.0);
  double bridge_offset_V = 0.0;
  double saturation_V = 10.0;  // amplifier output limit (Sec. 7.5.4)
};

// One reading of the amplifier output.
struct DeflectionReading {
  double output_V = 0.0;   // G2 (G1 V_out + V_off), clipped to ±saturation
  bool saturated = false;  // |unclipped output| > saturation_V
};

// The true scale S [m/V] of these electronics: dζ/dV of the amplified output.
double true_scale_m_per_V(const DeflectionElectronicsParams& p);

// Bridge voltage V_out for a deflection ζ (no amplification).
double bridge_output_V(const DeflectionElectronicsParams& p, double deflection_m);

// Amplified, saturated reading for a deflection ζ; `noise_V` is added to the
// amplifier output before clipping (0 for an ideal reading).
DeflectionReading read_deflection(const DeflectionElectronicsParams& p, double deflection_m, double noise_V = 0.0);

// Eq. 3.2 read back: deflection from the amplifier output and the calibrated
// S. `zero_V` is the output at zero deflection (the free-cantilever line; the
// thesis' experiments show it as e.g. -0.2 V, Sec. 7.5.4).
inline double deflection_from_output_m(double output_V, double scale_m_per_V, double zero_V = 0.0) {
  return scale_m_per_V * (output_V - zero_V);
}

// The calibration of Fig. 3.5. Input: a force curve on a hard surface, stage
// positions z (m, any direction) and amplifier outputs V, in the order the
// stage moved. The contact part is found as the points whose output differs
// from the free baseline (median of the first `baseline_fraction` of the
// points) by more than `contact_threshold_V`; the straight-line fit uses the
// unsaturated contact points whose excursion from the baseline lies between
// `fit_low` and `fit_high` of the largest unsaturated excursion (so the
// rounded knee at the contact point is left out).
struct ScaleCalibration {
  double scale_m_per_V = 0.0;  // S = 1 / |dV/dz|
  double slope_V_per_m = 0.0;  // fitted dV/dz (its sign gives the direction)
  double zero_V = 0.0;         // baseline output (free cantilever)
  double rms_residual_V = 0.0; // of the straight-line fit (z on V: in metres, see below)
  double scale_sigma_m_per_V = 0.0;  // standard error of S from the fit's residuals
  std::size_t points_used = 0;
  std::size_t points_saturated = 0;
};
struct ScaleCalibrationOptions {
  double baseline_fraction = 0.2;
  double contact_threshold_V = 0.05;
  double fit_low = 0.2;
  double fit_high = 0.9;
  double saturation_V = 10.0;
  // Fit z on V instead of V on z. A stage sensor's noise (an LVDT's 20 nm
  // against ~100 nm of contact travel) in the regressor biases an ordinary
  // V-on-z slope low by var(noise)/var(z) (regression dilution, ~1 %);
  // the deflection's own noise is far smaller against its volts of span,
  // so with z the dependent variable the slope is unbiased.
  bool regress_z_on_V = false;
};
// Throws telenano::InputError when the curve has too few contact points.
ScaleCalibration calibrate_scale(std::span<const double> stage_z_m, std::span<const double> output_V,
                                 const ScaleCalibrationOptions& options = {});

}  // namespace telenano::physics

// Simulated AFM topography of a known surface: the tip–sample dilation
// (physics/imaging/dilation.hpp, ERRATA.md "AFM imaging") in one of three modes, then
// the scanner's artefacts.
//
// Modes (thesis Sec. 3.2.2):
//   true     no tip: the true surface itself (artefacts still apply if asked).
//   contact  the tip's apex rides on the surface under constant deflection:
//            the image is the dilation of the surface by the tip. Hard
//            samples assumed (no indentation), particles fixed while imaged.
//   tapping  intermittent contact: the amplitude feedback holds the tip where
//            its interaction zone, a shell `tapping_interaction_m` thick
//            around the tip, meets the surface. Geometrically that is the
//            dilation by the tip grown by that shell — a blunter ("softer")
//            tip with apex radius R + d and the same cone angle — with the
//            constant offset d removed, so that a flat still images at 0.
//
// Artefacts, applied in this order after the dilation:
//   piezo drift  the sample creeps linearly in time during the frame (rows
//                top to bottom, each left to right): pixel (c, r) is taken at
//                time fraction τ = (r + (c + ½)/xres)/yres and records the
//                image at (x − τ·drift_x, y − τ·drift_y) (bilinear) plus τ·drift_z.
//   line offsets each scan line shifted by its own Gaussian offset (σ given).
//   noise        independent Gaussian noise per pixel (σ given).
// Tilt is a property of the sample (SampleSpec::tilt_*), not of the scan.
// All random parts are seeded: the same options give the same image.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "physics/core/height_map.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/imaging/tip_shape.hpp"
#include "physics/imaging/virtual_sample.hpp"

namespace telenano::physics {

enum class ScanMode { true_surface, contact, tapping };

// "true", "contact", "tapping" (the CLI's --mode names), and the inverse.
const char* scan_mode_name(ScanMode mode);
std::optional<ScanMode> parse_scan_mode(std::string_view name);

struct ScanOptions {
  ScanMode mode = ScanMode::contact;
  TipShape tip;                          // the real tip (apex radius R, cone angle)
  double tapping_interaction_m = 1e-9;   // tapping: shell d added to the tip
  double noise_m = 0;                    // per-pixel Gaussian noise, σ
  double line_offset_m = 0;              // per-line Gaussian offset, σ
  double drift_x_m = 0, drift_y_m = 0;   // lateral sample drift over the whole frame
  double drift_z_m = 0;                  // vertical (thermal) drift over the frame
  std::uint64_t seed = 1;                // noise and line offsets
};

// The tip the dilation uses: the real one in contact mode, the one grown by
// the interaction shell in tapping mode.
TipShape effective_tip(const ScanOptions& options);

// The simulated image of a surface. `known_plane` as in dilate() (a plane
// the surface contains; speeds the dilation up, changes nothing else).
// Title and metadata say the mode and tip. Throws telenano::InputError for
// invalid options.
core::HeightMap simulate_scan(const core::HeightMap& surface, const ScanOptions& options, const core::Plane& known_plane = {});
// The same for a virtual sample (its substrate plane is the known plane).
core::HeightMap simulate_scan(const VirtualSample& sample, const ScanOptions& options);

}  // namespace telenano::physics

#include "physics/imaging/afm_imaging.hpp"

#include <array>
#include <cmath>
#include <string>

#include "physics/core/error.hpp"
#include "physics/core/seeded_random.hpp"
#include "physics/imaging/dilation.hpp"

namespace telenano::physics {

namespace {

constexpr std::array<const char*, 3> kModeNames = {"true", "contact", "tapping"};

void check_options(const ScanOptions& o) {
  auto non_negative = [](double v, const char* what) {
    if (!(std::isfinite(v) && v >= 0)) throw InputError(std::string("scan: ") + what + " must be finite and >= 0");
  };
  non_negative(o.noise_m, "noise");
  non_negative(o.line_offset_m, "line offset");
  non_negative(o.tapping_interaction_m, "tapping interaction distance");
  if (!(std::isfinite(o.drift_x_m) && std::isfinite(o.drift_y_m) && std::isfinite(o.drift_z_m)))
    throw InputError("scan: drift must be finite");
  if (o.mode != ScanMode::true_surface) o.tip.validate();
}

// Lateral and vertical drift, linear in the time each pixel is taken.
core::HeightMap apply_drift(const core::HeightMap& image, const ScanOptions& o) {
  core::HeightMap out = image;
  const double frame = double(image.xres) * image.yres;
  for (int r = 0; r < image.yres; ++r)
    for (int c = 0; c < image.xres; ++c) {
      const double tau = (double(r) * image.xres + c + 0.5) / frame;
      double z = image.at(c, r);
      if (o.drift_x_m != 0 || o.drift_y_m != 0)
        z = sample_bilinear(image, image.x_of_col(c) - tau * o.drift_x_m, image.y_of_row(r) - tau * o.drift_y_m);
      out.at(c, r) = z + tau * o.drift_z_m;
    }
  return out;
}

}  // namespace

const char* scan_mode_name(ScanMode mode) { return kModeNames[std::size_t(mode)]; }

std::optional<ScanMode> parse_scan_mode(std::string_view name) {
  for (std::size_t i = 0; i < kModeNames.size(); ++i)
    if (name == kModeNames[i]) return ScanMode(i);
  return std::nullopt;
}

TipShape effective_tip(const ScanOptions& options) {
  TipShape tip = options.tip;
  // The tip grown by a shell d: a sphere R + d; a rounded cone with the same
  // angle and apex radius R + d (the offset of a cone is a rounded cone).
  if (options.mode == ScanMode::tapping) tip.apex_radius_m += options.tapping_interaction_m;
  return tip;
}

core::HeightMap simulate_scan(const core::HeightMap& surface, const ScanOptions& options, const core::Plane& known_plane) {
  check_options(options);
  surface.validate();
  core::HeightMap image = options.mode == ScanMode::true_surface ? surface : dilate(surface, effective_tip(options), known_plane);

  if (options.drift_x_m != 0 || options.drift_y_m != 0 || options.drift_z_m != 0) image = apply_drift(image, options);
  if (options.line_offset_m > 0) {
    core::SeededRandom rng(core::derive_seed(options.seed, 1));
    for (int r = 0; r < image.yres; ++r) {
      const double offset = options.line_offset_m * rng.gaussian();
      for (int c = 0; c < image.xres; ++c) image.at(c, r) += offset;
    }
  }
  if (options.noise_m > 0) {
    core::SeededRandom rng(core::derive_seed(options.seed, 2));
    for (double& z : image.data) z += options.noise_m * rng.gaussian();
  }

  const char* mode = scan_mode_name(options.mode);
  image.title = options.mode == ScanMode::true_surface ? "Topography (true surface)"
                                                        : std::string("Topography (simulated ") + mode + " scan)";
  image.metadata["telenano.mode"] = mode;
  if (options.mode != ScanMode::true_surface) image.metadata["telenano.tip"] = options.tip.describe();
  return image;
}

core::HeightMap simulate_scan(const VirtualSample& sample, const ScanOptions& options) {
  return simulate_scan(sample.surface, options, sample.substrate);
}

}  // namespace telenano::physics

#include "physics/imaging/virtual_sample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "physics/core/error.hpp"
#include "physics/core/geometry.hpp"
#include "physics/core/seeded_random.hpp"

namespace telenano::physics {

namespace {

constexpr std::array<const char*, 6> kKindNames = {"flat", "particles", "grating", "digit", "qdots", "mica"};

std::string metres(double x) {
  std::ostringstream s;
  s << x << " m";
  return s.str();
}

// ---- Particles and dots: layout -------------------------------------------

// Random non-overlapping placements, each wholly inside the image (rejection
// sampling, largest first so that dense layouts still fit).
std::vector<Placement> random_layout(const SampleSpec& spec, const char* what) {
  std::vector<double> radii;
  for (int i = 0; i < spec.count; ++i) radii.push_back(spec.radii_m[std::size_t(i) % spec.radii_m.size()]);
  std::stable_sort(radii.begin(), radii.end(), [](double a, double b) { return a > b; });
  core::SeededRandom rng(core::derive_seed(spec.seed, 0));
  std::vector<Placement> out;
  for (double r : radii) {
    if (2 * r > spec.xreal_m || 2 * r > spec.yreal_m)
      throw InputError(std::string(what) + " of radius " + metres(r) + " does not fit in the " + metres(spec.xreal_m) +
                       " x " + metres(spec.yreal_m) + " image");
    bool placed = false;
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
      Placement p{rng.uniform(r, spec.xreal_m - r), rng.uniform(r, spec.yreal_m - r), r};
      placed = std::all_of(out.begin(), out.end(), [&](const Placement& q) {
        return std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) >= p.radius_m + q.radius_m;
      });
      if (placed) out.push_back(p);
    }
    if (!placed)
      throw InputError("cannot place " + std::to_string(spec.count) + " " + what + "s without overlap in the " +
                       metres(spec.xreal_m) + " x " + metres(spec.yreal_m) + " image (use fewer or smaller ones)");
  }
  return out;
}

// Explicit placements: centres inside the image, no two overlapping.
void check_placements(const SampleSpec& spec, const char* what) {
  const auto& ps = spec.placements;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Placement& p = ps[i];
    const std::string name = std::string(what) + " " + std::to_string(i + 1);
    if (!(std::isfinite(p.radius_m) && p.radius_m > 0)) throw InputError(name + ": radius must be positive");
    if (!(p.x_m >= 0 && p.x_m <= spec.xreal_m && p.y_m >= 0 && p.y_m <= spec.yreal_m))
      throw InputError(name + ": centre (" + metres(p.x_m) + ", " + metres(p.y_m) + ") is outside the " +
                       metres(spec.xreal_m) + " x " + metres(spec.yreal_m) + " image");
    for (std::size_t j = 0; j < i; ++j) {
      const Placement& q = ps[j];
      // A relative tolerance so that particles placed exactly touching pass.
      if (std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) < (p.radius_m + q.radius_m) * (1 - 1e-12))
        throw InputError(name + " overlaps " + what + " " + std::to_string(j + 1));
    }
  }
}

std::vector<Placement> layout(const SampleSpec& spec, const char* what) {
  if (!spec.placements.empty()) {
    check_placements(spec, what);
    return spec.placements;
  }
  if (spec.count < 0) throw InputError(std::string(what) + " count must not be negative");
  if (spec.count > 0 && spec.radii_m.empty()) throw InputError(std::string(what) + " radii are missing");
  for (double r : spec.radii_m)
    if (!(std::isfinite(r) && r > 0)) throw InputError(std::string(what) + " radius must be positive");
  return random_layout(spec, what);
}

// Apply `shape(dx, dy)` (height above the substrate, or NaN outside) to the
// pixels within `reach` of (x, y), keeping the highest surface.
template <class Shape>
void raise_around(core::HeightMap& map, double x, double y, double reach, Shape shape) {
  const int c0 = std::max(0, int(std::floor((x - reach) / map.dx_m())));
  const int c1 = std::min(map.xres - 1, int(std::ceil((x + reach) / map.dx_m())));
  const int r0 = std::max(0, int(std::floor((y - reach) / map.dy_m())));
  const int r1 = std::min(map.yres - 1, int(std::ceil((y + reach) / map.dy_m())));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const double h = shape(map.x_of_col(c) - x, map.y_of_row(r) - y);
      if (h > map.at(c, r)) map.at(c, r) = h;
    }
}

// Spheres resting on z = 0: their upper halves, r + sqrt(r² − d²).
void draw_particles(VirtualSample& s, const std::vector<Placement>& placements) {
  for (const Placement& p : placements) {
    const double r = p.radius_m;
    raise_around(s.surface, p.x_m, p.y_m, r, [r](double dx, double dy) {
      const double d2 = dx * dx + dy * dy;
      return d2 <= r * r ? r + std::sqrt(r * r - d2) : 0.0;
    });
    s.particles.push_back({p.x_m, p.y_m, r, r});
  }
}

// Spherical caps of base radius a and height h: a sphere of radius
// ρ = (a² + h²)/(2h) whose centre sits at z = h − ρ, below the substrate.
void draw_dots(VirtualSample& s, const std::vector<Placement>& placements, double height_ratio) {
  if (!(height_ratio > 0 && height_ratio <= 1)) throw InputError("dot height ratio must be in (0, 1]");
  for (const Placement& p : placements) {
    const double a = p.radius_m, h = height_ratio * a;
    const double rho = (a * a + h * h) / (2 * h), zc = h - rho;
    raise_around(s.surface, p.x_m, p.y_m, a, [=](double dx, double dy) {
      const double d2 = dx * dx + dy * dy;
      return d2 <= a * a ? std::max(0.0, zc + std::sqrt(rho * rho - d2)) : 0.0;
    });
    s.dots.push_back({p.x_m, p.y_m, a, h});
  }
}

// ---- Grating ----------------------------------------------------------------

// Lines along y: raised where the position within the period, measured from a
// quarter period before the first line, is below the duty fraction.
void draw_grating(core::HeightMap& map, const SampleSpec& spec) {
  if (!(spec.grating_pitch_m > 0 && spec.grating_step_m > 0 && spec.grating_duty > 0 && spec.grating_duty < 1))
    throw InputError("grating: pitch and step must be positive and the duty in (0, 1)");
  for (int c = 0; c < map.xres; ++c) {
    const double phase = map.x_of_col(c) / spec.grating_pitch_m - 0.25;
    const bool raised = phase - std::floor(phase) < spec.grating_duty;
    for (int r = 0; r < map.yres; ++r) map.at(c, r) = raised ? spec.grating_step_m : 0.0;
  }
}

// ---- Digit ------------------------------------------------------------------

struct Stroke {
  double u0, v0, u1, v1;  // in glyph units: u right (0..0.6), v down (0..1)
};

// Seven-segment strokes (a nicer '4' and '7'), drawn as round-capped lines.
std::vector<Stroke> digit_strokes(int digit) {
  const double w = 0.6;
  const Stroke A{0, 0, w, 0}, B{w, 0, w, 0.5}, C{w, 0.5, w, 1}, D{0, 1, w, 1}, E{0, 0.5, 0, 1}, F{0, 0, 0, 0.5},
      G{0, 0.5, w, 0.5};
  switch (digit) {
    case 0: return {A, B, C, D, E, F};
    case 1: return {B, C};
    case 2: return {A, B, G, E, D};
    case 3: return {A, B, G, C, D};
    case 4: return {{0.75 * w, 0, 0, 0.65}, {0, 0.65, w, 0.65}, {0.75 * w, 0, 0.75 * w, 1}};
    case 5: return {A, F, G, C, D};
    case 6: return {A, F, G, E, D, C};
    case 7: return {A, {w, 0, 0.3 * w, 1}};
    case 8: return {A, B, C, D, E, F, G};
    case 9: return {A, B, C, D, F, G};
    default: throw InputError("digit must be 0-9, not " + std::to_string(digit));
  }
}

// The glyph is 0.7 of the shorter image side tall, centred; strokes are 0.14
// of the glyph height wide and etched `digit_depth_m` deep with vertical walls.
void draw_digit(core::HeightMap& map, const SampleSpec& spec) {
  if (!(spec.digit_depth_m > 0)) throw InputError("digit: depth must be positive");
  const auto strokes = digit_strokes(spec.digit);
  const double glyph_h = 0.7 * std::min(map.xreal_m, map.yreal_m), half_width = 0.07 * glyph_h;
  const double xc = 0.5 * map.xreal_m, yc = 0.5 * map.yreal_m;
  auto to_x = [&](double u) { return xc + (u - 0.3) * glyph_h; };
  auto to_y = [&](double v) { return yc + (v - 0.5) * glyph_h; };
  for (int r = 0; r < map.yres; ++r)
    for (int c = 0; c < map.xres; ++c) {
      const double x = map.x_of_col(c), y = map.y_of_row(r);
      for (const Stroke& s : strokes)
        if (core::distance_to_segment({x, y}, {to_x(s.u0), to_y(s.v0)}, {to_x(s.u1), to_y(s.v1)}) <= half_width) {
          map.at(c, r) = -spec.digit_depth_m;
          break;
        }
    }
}

// ---- Mica -------------------------------------------------------------------

// Hexagonal lattice with one lattice vector along x: the sum of three cosines
// over the reciprocal vectors b1 = (2π/a)(1, −1/√3), b2 = (2π/a)(0, 2/√3),
// b3 = −b1 − b2, which lies in [−1.5, 3] and peaks (3) on the lattice sites.
// Scaled to [0, corrugation].
void draw_mica(core::HeightMap& map, const SampleSpec& spec) {
  if (!(spec.mica_period_m > 0 && spec.mica_corrugation_m > 0))
    throw InputError("mica: period and corrugation must be positive");
  const double k = 2 * std::numbers::pi / spec.mica_period_m, s3 = 1 / std::sqrt(3.0);
  for (int r = 0; r < map.yres; ++r)
    for (int c = 0; c < map.xres; ++c) {
      const double x = map.x_of_col(c), y = map.y_of_row(r);
      const double f = std::cos(k * (x - s3 * y)) + std::cos(k * 2 * s3 * y) + std::cos(k * (-x - s3 * y));
      map.at(c, r) = spec.mica_corrugation_m * (f + 1.5) / 4.5;
    }
}

// ---- Tilt -------------------------------------------------------------------

// z += tan(tilt_x)·(x − W/2) + tan(tilt_y)·(y − H/2), on the surface and the
// particle centres alike.
void tilt(VirtualSample& s, const SampleSpec& spec) {
  const double bx = std::tan(spec.tilt_x_deg * std::numbers::pi / 180);
  const double by = std::tan(spec.tilt_y_deg * std::numbers::pi / 180);
  s.substrate = core::Plane{-bx * 0.5 * spec.xreal_m - by * 0.5 * spec.yreal_m, bx, by};
  if (bx == 0 && by == 0) return;
  auto plane = [&](double x, double y) { return s.substrate.a + bx * x + by * y; };
  for (int r = 0; r < s.surface.yres; ++r)
    for (int c = 0; c < s.surface.xres; ++c)
      s.surface.at(c, r) += plane(s.surface.x_of_col(c), s.surface.y_of_row(r));
  for (Particle& p : s.particles) p.z_m += plane(p.x_m, p.y_m);
}

}  // namespace

const char* sample_kind_name(SampleKind kind) { return kKindNames[std::size_t(kind)]; }

std::optional<SampleKind> parse_sample_kind(std::string_view name) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i)
    if (name == kKindNames[i]) return SampleKind(i);
  return std::nullopt;
}

std::string sample_kind_list() {
  std::string out;
  for (const char* n : kKindNames) out += (out.empty() ? "" : "|") + std::string(n);
  return out;
}

SampleSpec default_spec(SampleKind kind) {
  SampleSpec s;
  s.kind = kind;
  switch (kind) {
    case SampleKind::flat:
      s.xreal_m = s.yreal_m = 5e-6;
      s.xres = s.yres = 256;
      break;
    case SampleKind::particles:
      // Two of each thesis particle size (2, 1 and 0.484 µm across).
      s.xreal_m = s.yreal_m = 10e-6;
      s.xres = s.yres = 512;
      s.count = 6;
      s.radii_m = {1e-6, 0.5e-6, 0.242e-6};
      break;
    case SampleKind::grating:
      s.xreal_m = s.yreal_m = 10e-6;
      s.xres = s.yres = 512;
      break;
    case SampleKind::digit:
      s.xreal_m = s.yreal_m = 8e-6;  // Fig. 3.7
      s.xres = s.yres = 512;
      break;
    case SampleKind::qdots:
      s.xreal_m = s.yreal_m = 150e-9;  // Fig. 4.5
      s.xres = s.yres = 256;
      s.count = 12;
      s.radii_m = {6e-9};  // 12 nm across, 4 nm high
      break;
    case SampleKind::mica:
      s.xreal_m = s.yreal_m = 8e-9;  // Fig. 3.8
      s.xres = s.yres = 256;
      break;
  }
  return s;
}

double default_tip_radius_m(SampleKind kind) {
  switch (kind) {
    case SampleKind::qdots: return 10e-9;
    case SampleKind::mica: return 0.2e-9;
    default: return 30e-9;
  }
}

VirtualSample make_sample(const SampleSpec& spec) {
  if (!(std::isfinite(spec.xreal_m) && spec.xreal_m > 0 && std::isfinite(spec.yreal_m) && spec.yreal_m > 0))
    throw InputError("sample size must be positive");
  if (spec.xres < 2 || spec.yres < 2) throw InputError("sample needs at least 2x2 pixels");
  if (!(std::abs(spec.tilt_x_deg) < 90 && std::abs(spec.tilt_y_deg) < 90))
    throw InputError("sample tilt must be within (-90, 90) degrees");
  VirtualSample s;
  s.kind = spec.kind;
  s.surface = core::HeightMap(spec.xres, spec.yres, spec.xreal_m, spec.yreal_m);
  s.surface.title = std::string("True surface (") + sample_kind_name(spec.kind) + ")";
  s.surface.metadata["telenano.kind"] = sample_kind_name(spec.kind);
  if (spec.kind != SampleKind::particles && spec.kind != SampleKind::qdots && !spec.placements.empty())
    throw InputError(std::string("the ") + sample_kind_name(spec.kind) + " sample takes no particles");
  switch (spec.kind) {
    case SampleKind::flat: break;
    case SampleKind::particles: draw_particles(s, layout(spec, "particle")); break;
    case SampleKind::grating: draw_grating(s.surface, spec); break;
    case SampleKind::digit:
      draw_digit(s.surface, spec);
      s.surface.metadata["telenano.digit"] = std::to_string(spec.digit);
      break;
    case SampleKind::qdots: draw_dots(s, layout(spec, "dot"), spec.dot_height_ratio); break;
    case SampleKind::mica: draw_mica(s.surface, spec); break;
  }
  s.surface.metadata["telenano.seed"] = std::to_string(spec.seed);
  tilt(s, spec);
  return s;
}

}  // namespace telenano::physics

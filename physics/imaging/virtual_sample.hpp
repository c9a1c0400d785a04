// Virtual samples: the true surfaces the thesis worked on, as height maps in
// metres, with the list of particles on them.
//
//   flat       Si substrate (optionally tilted)
//   particles  gold-coated latex spheres on the flat (thesis Ch. 7: 2, 1 and
//              0.484 µm particles, i.e. radii 1, 0.5 and 0.242 µm, Fig. 4.6)
//   grating    Si grating: lines of 480 nm height (Fig. 6.19)
//   digit      FIB-etched digit in Si, 0.2 µm deep (the '4' of Fig. 3.7, the
//              '3' of Fig. 6.20)
//   qdots      lens-shaped InAs quantum dots of about 10 nm (Fig. 4.4-4.5)
//   mica       mica-like hexagonal atomic lattice, 8x8 nm (Fig. 3.8)
//
// Coordinates: x to the right, y down the rows, both measured from the
// image's top-left corner (Gwyddion's convention, HeightMap's too); z up,
// with the untilted substrate top at z = 0.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "physics/core/height_map.hpp"
#include "physics/core/height_map_ops.hpp"

namespace telenano::physics {

enum class SampleKind { flat, particles, grating, digit, qdots, mica };

// "flat", "particles", ... (the CLI's KIND names).
const char* sample_kind_name(SampleKind kind);
// The inverse; nullopt for an unknown name.
std::optional<SampleKind> parse_sample_kind(std::string_view name);
// "flat|particles|grating|digit|qdots|mica", for messages and help.
std::string sample_kind_list();

// A sphere resting on the substrate. Centre in metres (x, y from the image's
// top-left corner; z above the untilted substrate plane, so z = radius on an
// untilted flat), radius in metres.
struct Particle {
  double x_m = 0, y_m = 0, z_m = 0;
  double radius_m = 0;
};

// A lens-shaped dot: a spherical cap of the given base radius and height,
// standing on the substrate at (x, y). Dots are part of the surface and not
// movable, so they are not Particles.
struct QuantumDot {
  double x_m = 0, y_m = 0;
  double base_radius_m = 0, height_m = 0;
};

// Where a user asked for a particle (or a dot): centre x, y and radius.
struct Placement {
  double x_m = 0, y_m = 0, radius_m = 0;
};

// Everything that defines a virtual sample. default_spec() gives each kind's
// sensible defaults; change what you need, then make_sample().
struct SampleSpec {
  SampleKind kind = SampleKind::particles;
  double xreal_m = 10e-6, yreal_m = 10e-6;  // image size
  int xres = 512, yres = 512;               // pixels

  // particles and qdots: explicit placements, or (when empty) `count`
  // random non-overlapping ones whose radii cycle through `radii_m`.
  std::vector<Placement> placements;
  int count = 0;
  std::vector<double> radii_m;
  std::uint64_t seed = 1;  // random layout (particles, dots)

  // Sample tilt: the substrate plane rises by tan(tilt_x) per metre in x and
  // tan(tilt_y) in y, about the image centre (heights are sheared vertically,
  // as an AFM sees a tilted mount).
  double tilt_x_deg = 0, tilt_y_deg = 0;

  double grating_pitch_m = 3e-6;      // grating: line period
  double grating_step_m = 480e-9;     // grating: line height (Fig. 6.19)
  double grating_duty = 0.5;          // grating: fraction of the period that is raised
  int digit = 4;                      // digit: which one (0-9); '4' as in Fig. 3.7
  double digit_depth_m = 0.2e-6;      // digit: FIB etch depth (Fig. 3.7)
  double dot_height_ratio = 2.0 / 3;  // qdots: cap height / base radius
  double mica_period_m = 0.52e-9;     // mica: hexagonal lattice constant
  double mica_corrugation_m = 0.1e-9; // mica: peak-to-valley height of the lattice
};

// Each kind's defaults: size, pixels, particle or dot layout.
SampleSpec default_spec(SampleKind kind);
// The tip apex radius a simulated scan of this kind uses unless told
// otherwise (30 nm as in thesis Sec. 6.3; 10 nm for quantum dots; an
// atomically sharp 0.2 nm apex for the mica lattice).
double default_tip_radius_m(SampleKind kind);

// A generated sample: its true surface and what lies on it.
struct VirtualSample {
  SampleKind kind = SampleKind::flat;
  core::HeightMap surface;                // true surface, z in metres
  std::vector<Particle> particles;  // spheres (kind particles)
  std::vector<QuantumDot> dots;     // dots (kind qdots)
  core::Plane substrate;                  // the substrate plane z = a + bx·x + by·y (tilt)
};

// Build the sample. Throws telenano::InputError for inconsistent specs
// (sizes, overlapping or out-of-image placements, a layout that cannot be
// placed without overlap).
VirtualSample make_sample(const SampleSpec& spec);

}  // namespace telenano::physics

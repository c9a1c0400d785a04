// The options every command that builds a simulated sample shares
// (`telenano sample KIND`, `telenano snapshot --sample KIND`, ...), and the
// function that turns them into a virtual sample and its simulated scan.
//
//   Args args("telenano snapshot", ...);
//   add_sample_options(args);              // --size-m --pixels --mode ... --seed
//   if (!args.parse(argv)) return 0;
//   SimulatedSample s = simulate_sample(kind, args);   // kind: "particles", "digit:3", ...
//   s.scan        the simulated image (HeightMap, metres)
//   s.sample      the true surface and its particles (physics/imaging/virtual_sample.hpp)
//   sample_summary(s)   the JSON description `telenano sample` prints
#pragma once

#include <string>
#include <vector>

#include "app/cli/cli_args.hpp"
#include "physics/core/json.hpp"
#include "physics/imaging/afm_imaging.hpp"
#include "physics/imaging/virtual_sample.hpp"

namespace telenano::app {

// Declares --size-m X[,Y] --pixels N[,M] --mode true|contact|tapping
// --tip-radius-m R --tip-half-angle-deg A --particles-m "x,y,r;..."
// --count N --radius-m R --noise-m S --tilt-deg X,Y --seed N.
void add_sample_options(Args& args);
// Their names, e.g. for a command that takes a file instead and must refuse them.
std::vector<std::string> sample_option_names();

// "flat|particles|grating|digit|qdots|mica (digit:N for another digit)".
std::string sample_kind_help();

// What the options ask for, validated. `kind` is a KIND name, or digit:N
// (N = 0-9) for a digit other than the default '4'. Bad values, and options
// that do not apply to the kind or mode, throw telenano::InputError through
// args.fail (one line naming the option).
struct SampleRequest {
  physics::SampleSpec spec;
  physics::ScanOptions scan;
};
SampleRequest sample_request(const std::string& kind, const Args& args);

struct SimulatedSample {
  SampleRequest request;
  physics::VirtualSample sample;  // true surface, particles, dots
  core::HeightMap scan;        // the image in the requested --mode
};
// Builds the sample and simulates its scan (errors as for sample_request).
SimulatedSample simulate_sample(const std::string& kind, const Args& args);
SimulatedSample simulate_sample(const SampleRequest& request);

// {"kind", "digit" (digit only), "mode", "xres", "yres", "xreal_m", "yreal_m",
//  "tip": {"shape", "radius_m", "half_angle_deg" (cone)} (not for mode true),
//  "noise_m", "tilt_deg": [x, y], "seed", "z_min", "z_max" (of the scan),
//  "particles": [{"x_m", "y_m", "z_m", "radius_m"}...],
//  "dots": [{"x_m", "y_m", "base_radius_m", "height_m"}...] (qdots only)}
json::Value sample_summary(const SimulatedSample& simulated);

}  // namespace telenano::app

// The height maps the view benchmarks draw and pick on.
#pragma once

#include "physics/core/height_map.hpp"

namespace telenano::app {

// A realistic large scan: the default particles sample (radii 1, 0.5 and
// 0.242 µm on 10 µm) imaged in contact mode by a 30 nm tip, with `noise_m`
// of scan noise, or its true surface (vertical particle flanks: the hard
// case), at pixels x pixels.
core::HeightMap particles_scan(int pixels, bool true_surface, double noise_m);

}  // namespace telenano::app

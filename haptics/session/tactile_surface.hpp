// The surface a tip apex can reach over a virtual sample: the sample dilated
// by a cone-and-sphere tip (physics/imaging/tip_shape.hpp, ERRATA "AFM
// imaging"): the slave's tip rides on it in the tactile scenarios.
#pragma once

#include "physics/core/height_map.hpp"
#include "physics/imaging/virtual_sample.hpp"

namespace telenano::haptics {

core::HeightMap reachable_surface(const physics::SampleSpec& spec, double apex_radius_m, double half_angle_deg);

}  // namespace telenano::haptics

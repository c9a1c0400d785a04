// The surface a tip apex can reach over a virtual sample: the sample dilated
// by a cone-and-sphere tip (ERRATA "AFM imaging"). Kept in its own file:
// physics/imaging/tip_shape.hpp's TipShape and physics/params/params.hpp's TipShape are
// different types with the same name and cannot meet in one translation unit.
#pragma once

#include "physics/core/height_map.hpp"
#include "physics/imaging/virtual_sample.hpp"

namespace telenano::haptics {

core::HeightMap reachable_surface(const physics::SampleSpec& spec, double apex_radius_m, double half_angle_deg);

}  // namespace telenano::haptics

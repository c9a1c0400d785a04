#include "haptics/session/tactile_surface.hpp"

#include "physics/imaging/dilation.hpp"
#include "physics/imaging/tip_shape.hpp"

namespace telenano::haptics {

core::HeightMap reachable_surface(const physics::SampleSpec& spec, double apex_radius_m, double half_angle_deg) {
  const physics::VirtualSample sample = physics::make_sample(spec);
  return physics::dilate(sample.surface, physics::TipShape::cone(half_angle_deg, apex_radius_m), sample.substrate);
}

}  // namespace telenano::haptics

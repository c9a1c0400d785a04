#include "app/bench/bench_maps.hpp"

#include "physics/imaging/afm_imaging.hpp"
#include "physics/imaging/virtual_sample.hpp"

namespace telenano::app {

core::HeightMap particles_scan(int pixels, bool true_surface, double noise_m) {
  physics::SampleSpec spec = physics::default_spec(physics::SampleKind::particles);
  spec.xres = spec.yres = pixels;
  const physics::VirtualSample sample = physics::make_sample(spec);
  physics::ScanOptions scan;
  scan.mode = true_surface ? physics::ScanMode::true_surface : physics::ScanMode::contact;
  scan.noise_m = noise_m;
  return physics::simulate_scan(sample, scan);
}

}  // namespace telenano::app

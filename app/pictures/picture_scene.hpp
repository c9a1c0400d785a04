// What `telenano snapshot` (and the demo's picture) draws: the map from a
// file or a virtual sample, the view settings from the command line, and
// the scene (tip, trail, particles) — kept apart from cmd_snapshot.cpp so
// that other commands can render the same way.
#pragma once

#include <string>

#include "app/cli/cli_args.hpp"
#include "physics/core/height_map.hpp"
#include "physics/core/scene.hpp"
#include "render/renderer.hpp"

namespace telenano::app {

struct PictureInputs {
  core::HeightMap map;          // what the 3-D and 2-D views show
  core::HeightMap om_surface;   // what the synthetic OM image sees (the true surface)
  core::Scene scene;            // particles (samples); tip and trail from options
  double tip_radius_m = 20e-9;
  std::string source;              // "FILE:channel N" or "sample KIND"
};

// FILE's channel ("N" or "id:K", app/cli/file_info.hpp pick_channel),
// levelled as asked ("none" | "plane" | "rows").
PictureInputs file_inputs(const std::string& path, const std::string& channel, const std::string& level);
// A virtual sample and its simulated scan (app/cli/sample_options.hpp).
PictureInputs sample_inputs(const std::string& kind, const Args& args);
PictureInputs sample_inputs(const struct SimulatedSample& simulated, const std::string& kind);

struct PictureSettings {
  render::View3DSettings view3d;
  render::View2DSettings view2d;
};
// --alpha-xy --alpha-z --azimuth-deg --elevation-deg --zoom --orthographic
// --colormap --tip-scale --tip-model --axes --scale-bar --lod --profile-m --trace-m.
PictureSettings picture_settings(const Args& args);
// in.scene plus --tip-m (Z from the surface when omitted), --tip-radius-m, --trail-m.
core::Scene snapshot_scene(const Args& args, const PictureInputs& inputs);

}  // namespace telenano::app

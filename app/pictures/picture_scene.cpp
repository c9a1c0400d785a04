#include "app/pictures/picture_scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/cli/file_info.hpp"
#include "app/cli/sample_options.hpp"
#include "app/edge/height_file.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"

namespace telenano::app {

namespace {

// "a,b,c;d,e,f;..." -> groups of `per` numbers.
std::vector<std::vector<double>> parse_groups(const Args& args, const std::string& name, std::size_t per_min,
                                              std::size_t per_max) {
  std::vector<std::vector<double>> out;
  std::stringstream groups(args.str(name));
  std::string group;
  while (std::getline(groups, group, ';')) {
    if (group.empty()) continue;
    std::vector<double> values;
    std::stringstream items(group);
    std::string item;
    while (std::getline(items, item, ',')) {
      const auto v = parse_double(item);
      if (!v) args.fail(name + ": '" + item + "' is not a number");
      values.push_back(*v);
    }
    if (values.size() < per_min || values.size() > per_max)
      args.fail(name + ": each point needs " + std::to_string(per_min) +
                (per_max > per_min ? "-" + std::to_string(per_max) : "") + " numbers, got '" + group + "'");
    out.push_back(values);
  }
  if (out.empty()) args.fail(name + ": no points given");
  return out;
}

}  // namespace

PictureInputs file_inputs(const std::string& path, const std::string& channel_spec, const std::string& level) {
  core::AfmFile file = edge::load_height_file(path);
  const std::size_t channel = pick_channel(file, channel_spec);
  PictureInputs in;
  in.map = std::move(file.channels[channel]);
  if (level == "plane") core::level_plane(in.map);
  if (level == "rows") core::level_rows_median(in.map);
  // The microscope sees relief: a channel that is not a height (current,
  // phase, ...) gives it a flat Si surface.
  in.om_surface = in.map;
  if (in.map.z_unit != "m") std::fill(in.om_surface.data.begin(), in.om_surface.data.end(), 0.0);
  in.source = path + ":channel " + std::to_string(channel);
  return in;
}

PictureInputs sample_inputs(const std::string& kind, const Args& args) {
  return sample_inputs(simulate_sample(kind, args), kind);
}

PictureInputs sample_inputs(const SimulatedSample& s, const std::string& kind) {
  PictureInputs in;
  in.map = s.scan;
  in.om_surface = s.sample.surface;
  for (std::size_t i = 0; i < s.sample.particles.size(); ++i) {
    const auto& p = s.sample.particles[i];
    in.scene.particles.push_back({{p.x_m, p.y_m, p.z_m}, p.radius_m, int(i), false, false});
  }
  in.tip_radius_m = s.request.scan.tip.apex_radius_m;
  in.source = "sample " + kind;
  return in;
}

PictureSettings picture_settings(const Args& args) {
  PictureSettings s;
  auto& v3 = s.view3d;
  v3.xy_range = render::kReferenceXyRange * args.number("--alpha-xy", 1.0, 1e-3, 1e3);
  v3.z_range = render::kDefaultZRange * args.number("--alpha-z", 1.0, 1e-3, 1e3);
  using Camera = render::OrbitCamera;
  v3.camera.azimuth_deg = args.number("--azimuth-deg", v3.camera.azimuth_deg, -Camera::kMaxAbsAzimuthDeg, Camera::kMaxAbsAzimuthDeg);
  v3.camera.elevation_deg = args.number("--elevation-deg", v3.camera.elevation_deg, Camera::kMinElevationDeg, Camera::kMaxElevationDeg);
  v3.camera.zoom = args.number("--zoom", 1.0, Camera::kMinZoom, Camera::kMaxZoom);
  v3.camera.orthographic = args.has("--orthographic") && args.boolean("--orthographic", false);
  v3.axes = args.has("--axes") && args.boolean("--axes", false);
  v3.scale_bar = !args.has("--scale-bar") || args.boolean("--scale-bar", true);
  v3.lod = !args.has("--lod") || args.boolean("--lod", true);
  v3.show_particles = args.has("--particle-spheres") && args.boolean("--particle-spheres", false);
  v3.tip_scale = args.choice("--tip-scale", "enlarged", {"true", "enlarged"}) == "true" ? render::TipScale::true_scale
                                                                                        : render::TipScale::enlarged;
  v3.tip_model = args.choice("--tip-model", "sphere", {"sphere", "mesh"}) == "mesh" ? render::TipModel::mesh
                                                                                    : render::TipModel::sphere;
  auto& v2 = s.view2d;
  v2.scale_bar = v3.scale_bar;
  if (args.has("--colormap")) {
    v3.colormap = v2.colormap = render::parse_colormap(args.str("--colormap"));
  } else {
    v3.colormap = render::Colormap::gold;  // 3-D: Gwyddion-like gold; 2-D: gray (Fig. 4.4)
    v2.colormap = render::Colormap::gray;
  }
  if (args.has("--profile-m")) {
    const auto p = args.numbers("--profile-m", 4, 4, -1, 1);
    v2.profile_m = std::array<Eigen::Vector2d, 2>{Eigen::Vector2d(p[0], p[1]), Eigen::Vector2d(p[2], p[3])};
  }
  if (args.has("--trace-m")) {
    std::vector<Eigen::Vector2d> trace;
    for (const auto& g : parse_groups(args, "--trace-m", 2, 2)) trace.emplace_back(g[0], g[1]);
    v2.traces_m.push_back(std::move(trace));
  }
  return s;
}

core::Scene snapshot_scene(const Args& args, const PictureInputs& in) {
  core::Scene scene = in.scene;
  const double radius = args.number("--tip-radius-m", in.tip_radius_m, 1e-12, 1e-3);
  const auto surface_z = [&](double x, double y) {
    const double z = core::sample_bilinear(in.map, x, y);
    return std::isfinite(z) ? z : 0.0;
  };
  if (args.has("--tip-m")) {
    const auto p = args.numbers("--tip-m", 2, 3, -1, 1);
    core::TipState tip;
    tip.apex_m = {p[0], p[1], p.size() == 3 ? p[2] : surface_z(p[0], p[1])};
    tip.radius_m = radius;
    scene.tip = tip;
  }
  if (args.has("--trail-m")) {
    const auto points = parse_groups(args, "--trail-m", 2, 3);
    scene.trail_duration_s = 1.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& g = points[i];
      const double age = points.size() > 1 ? double(points.size() - 1 - i) / double(points.size()) : 0.0;
      scene.trail.push_back({{g[0], g[1], g.size() == 3 ? g[2] : surface_z(g[0], g[1])}, age});
    }
  }
  return scene;
}

}  // namespace telenano::app

// `telenano snapshot`: one picture of the Nano Visulator's views, rendered
// offscreen (OSMesa or EGL; no display, no GPU needed) and written as PNG.
// Prints {"output", "width", "height", "view", "renderer", "gl_context", "ms", ...}.
#include <chrono>
#include <filesystem>
#include <iostream>

#include "app/assets.hpp"
#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/height_file.hpp"
#include "app/mesh_loader.hpp"
#include "app/om_synthetic.hpp"
#include "app/png_file.hpp"
#include "app/sample_options.hpp"
#include "app/snapshot_scene.hpp"
#include "physics/error.hpp"
#include "render/context.hpp"
#include "render/framebuffer.hpp"
#include "render/gl.hpp"
#include "render/layout.hpp"
#include "render/renderer.hpp"

namespace telenano::app {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The options of `telenano sample` that only make sense with --sample.
const char* const kSampleOnly[] = {"--size-m",    "--pixels",   "--mode",    "--tip-half-angle-deg", "--particles-m",
                                   "--count",     "--radius-m", "--noise-m", "--tilt-deg",           "--seed"};

}  // namespace

int cmd_snapshot(const Argv& argv) {
  const auto t0 = std::chrono::steady_clock::now();
  Args args("telenano snapshot",
            "(FILE [--channel N] | --sample KIND [sample options]) -o OUT.png [options]",
            "Render the 3-D view (Eq. 4.1-4.3), the 2-D view, the OM panel or all three as the app lays\n"
            "them out, offscreen, into a PNG. Works without a display (OSMesa). See docs/visulator.md.");
  args.positional("FILE", "height-map file (.gwy .gsf .txt .png .tif, vendor formats via Gwyddion)", false)
      .option("--channel", "N", "channel of FILE (default 0)")
      .option("--sample", "KIND", "a virtual sample instead of a file: " + sample_kind_help())
      .option("--output", "OUT.png", "the PNG to write (required)")
      .alias("-o", "--output")
      .option("--width", "W", "picture width in pixels (default 1280)")
      .option("--height", "H", "picture height in pixels (default 800)")
      .option("--view", "3d|2d|om|composite", "what to draw (default 3d)")
      .option("--alpha-xy", "A", "factor on α_xy of Eq. 4.2, i.e. xy_range = 3.0·A (default 1)")
      .option("--alpha-z", "A", "factor on α_z of Eq. 4.3, i.e. z_range = 1.0·A: 2 doubles the relief (default 1)")
      .option("--azimuth-deg", "A", "camera azimuth: 0 looks from the front (image bottom), 90 from the right (default 30)")
      .option("--elevation-deg", "E", "camera elevation above the sample plane, 90 = top view (default 40)")
      .option("--zoom", "Z", "camera zoom, 1 frames the whole map (default 1)")
      .option("--orthographic", "true|false", "parallel projection (default false)")
      .option("--colormap", "NAME", "gray|gold|uniform (default gold in 3-D, gray in 2-D)")
      .option("--tip-m", "X,Y[,Z]", "draw the tip with its apex here (metres; Z defaults to the surface height)")
      .option("--tip-scale", "true|enlarged", "tip ball to scale or enlarged to stay visible (default enlarged)")
      .option("--tip-model", "sphere|mesh", "a ball, or the tip and cantilever meshes of assets/meshes (default sphere)")
      .option("--trail-m", "\"x,y,z;...\"", "recent tip positions, oldest first, drawn fading")
      .option("--profile-m", "X0,Y0,X1,Y1", "line-profile overlay in the 2-D view")
      .option("--trace-m", "\"x,y;...\"", "a mouse trace in the 2-D view")
      .option("--particle-spheres", "true|false",
              "draw the sample's particles as spheres too (default false: the scan already shows them)")
      .option("--axes", "true|false", "axes with SI ticks in the 3-D view (default false)")
      .option("--scale-bar", "true|false", "SI scale bars (default true)")
      .option("--level", "none|plane|rows", "level FILE first: plane fit or row medians (default none)")
      .option("--lod", "true|false", "level of detail in the 3-D view (default true; false: full mesh)")
      .option("--msaa", "N", "multisampling 0, 2, 4 or 8 (default 4)")
      .option("--gl", "auto|osmesa|egl", "offscreen GL context (default auto: OSMesa, else EGL)");
  add_sample_options(args);
  if (!args.parse(argv)) return 0;

  // What to draw.
  const bool from_sample = args.has("--sample");
  if (from_sample == !args.positionals().empty())
    args.fail("give either FILE or --sample KIND");
  if (!from_sample)
    for (const char* name : kSampleOnly)
      if (args.has(name)) args.fail(std::string(name) + " applies to --sample only");
  if (from_sample && args.has("--channel")) args.fail("--channel applies to FILE only");
  if (from_sample && args.has("--level")) args.fail("--level applies to FILE only");
  const std::string out_path = args.str("--output");
  if (out_path.empty()) args.fail("-o OUT.png is required");
  const int width = int(args.integer("--width", 1280, 16, 8192));
  const int height = int(args.integer("--height", 800, 16, 8192));
  const std::string view = args.choice("--view", "3d", {"3d", "2d", "om", "composite"});
  const int msaa = int(args.integer("--msaa", 4, 0, 8));

  SnapshotInputs in;
  if (from_sample) {
    in = sample_inputs(args.str("--sample"), args);
  } else {
    in = file_inputs(args.positional_at(0), int(args.integer("--channel", 0, 0, 1 << 20)),
                     args.choice("--level", "none", {"none", "plane", "rows"}));
  }
  const auto settings = snapshot_settings(args);
  in.scene = snapshot_scene(args, in);

  // GL and the renderer.
  const auto t_gl = std::chrono::steady_clock::now();
  auto context = render::create_headless_context(render::parse_headless_backend(args.choice("--gl", "auto", {"auto", "osmesa", "egl"})));
  render::Renderer renderer({shaders_dir(), ""});
  if (!renderer.font_error().empty())
    std::cerr << "telenano snapshot: no text (" << renderer.font_error() << ")\n";
  if (settings.view3d.tip_model == render::TipModel::mesh) {
    const TipMeshes meshes = load_tip_meshes();
    renderer.set_tip_meshes(meshes.tip, meshes.cantilever);
  }
  renderer.set_height_map(in.map);
  if (view == "om" || view == "composite") {
    OmOptions om;
    if (in.scene.tip) om.tip_m = in.scene.tip->apex_m.head<2>();
    renderer.set_om_frame(synthesize_om_image(in.om_surface, in.scene.particles, om), render::PixelOrder::rgb);
  }
  const double setup_ms = ms_since(t_gl);

  // Draw and read back.
  const auto t_draw = std::chrono::steady_clock::now();
  render::Framebuffer target(width, height, msaa);
  target.bind();
  render::TerrainDrawStats stats;
  const render::Viewport all{0, 0, width, height};
  if (view == "composite") {
    render::draw_composite(renderer, width, height, settings.view3d, settings.view2d, in.scene);
  } else {
    renderer.begin_frame(width, height);
    if (view == "3d") stats = renderer.draw_3d(all, settings.view3d, in.scene);
    if (view == "2d") renderer.draw_2d(all, settings.view2d, in.scene);
    if (view == "om") renderer.draw_om(all);
  }
  const render::Image image = target.read_rgba();
  const double draw_ms = ms_since(t_draw);
  const std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw FileError(out_path, "the folder " + parent.string() + " does not exist");
  write_png(image, out_path);

  const render::SceneScale scale = renderer.scene_scale(settings.view3d, in.scene);
  json::Value out;
  out["output"] = out_path;
  out["width"] = width;
  out["height"] = height;
  out["view"] = view;
  out["renderer"] = render::gl_renderer();
  out["gl_version"] = render::gl_version();
  out["gl_context"] = context->backend();
  out["source"] = in.source;
  out["xres"] = in.map.xres;
  out["yres"] = in.map.yres;
  out["alpha_xy_per_m"] = scale.alpha_xy;
  out["alpha_z_per_unit"] = scale.alpha_z;
  out["xy_range"] = scale.xy_range;
  out["z_range"] = scale.z_range;
  if (view == "3d") out["triangles"] = static_cast<long long>(stats.triangles);
  out["setup_ms"] = setup_ms;
  out["draw_ms"] = draw_ms;
  out["ms"] = ms_since(t0);
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace telenano::app

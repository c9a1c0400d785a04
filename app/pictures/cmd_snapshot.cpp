// `telenano snapshot`: one picture of the Nano Visulator's views, rendered
// offscreen (OSMesa or EGL; no display, no GPU needed) and written as PNG.
// Prints {"output", "width", "height", "view", "renderer", "gl_context", "ms", ...}.
#include <chrono>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/file_info.hpp"
#include "app/pictures/commands.hpp"
#include "app/pictures/picture.hpp"
#include "app/pictures/picture_scene.hpp"
#include "app/cli/sample_options.hpp"
#include "physics/core/error.hpp"
#include "render/context.hpp"

namespace telenano::app {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int cmd_snapshot(const Argv& argv) {
  const auto t0 = std::chrono::steady_clock::now();
  Args args("telenano snapshot",
            "(FILE [--channel N] | --sample KIND [sample options]) -o OUT.png [options]",
            "Render the 3-D view (Eq. 4.1-4.3), the 2-D view, the OM panel or all three as the app lays\n"
            "them out, offscreen, into a PNG. Works without a display (OSMesa). See docs/visulator.md.");
  args.positional("FILE", "height-map file (.gwy .gsf .txt .png .tif, vendor formats via Gwyddion)", false)
      .option("--channel", "N|id:K", "the channel of FILE: " + std::string(kChannelHelp) + "; default 0")
      .option("--sample", "KIND", "a virtual sample instead of a file: " + sample_kind_help())
      .output("OUT.png", "the PNG to write (required)")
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
    for (const std::string& name : sample_option_names())
      if (args.has(name)) args.fail(name + " applies to --sample only");
  if (from_sample && args.has("--channel")) args.fail("--channel applies to FILE only");
  if (from_sample && args.has("--level")) args.fail("--level applies to FILE only");
  const std::string out_path = args.str("--output");
  if (out_path.empty()) args.fail("-o OUT.png is required");
  const int width = int(args.integer("--width", 1280, 16, 8192));
  const int height = int(args.integer("--height", 800, 16, 8192));
  const std::string view = args.choice("--view", "3d", {"3d", "2d", "om", "composite"});
  const int msaa = int(args.integer("--msaa", 4, 0, 8));
  if (msaa != 0 && msaa != 2 && msaa != 4 && msaa != 8)
    args.fail("--msaa: " + std::to_string(msaa) + " is not one of 0, 2, 4, 8 (samples per pixel)");

  PictureInputs in;
  if (from_sample) {
    in = sample_inputs(args.str("--sample"), args);
  } else {
    in = file_inputs(args.positional_at(0), args.str("--channel", "0"),
                     args.choice("--level", "none", {"none", "plane", "rows"}));
  }
  const auto settings = picture_settings(args);
  in.scene = snapshot_scene(args, in);

  PictureOptions picture;
  picture.view = *parse_picture_view(view);
  picture.width = width;
  picture.height = height;
  picture.msaa = msaa;
  picture.backend = render::parse_headless_backend(args.choice("--gl", "auto", {"auto", "osmesa", "egl"}));
  const json::Value drawn = render_picture(in, settings, picture, out_path);

  json::Value out;
  out["output"] = out_path;
  out["width"] = width;
  out["height"] = height;
  out["view"] = view;
  out["source"] = in.source;
  out["xres"] = in.map.xres;
  out["yres"] = in.map.yres;
  for (const auto& [key, value] : drawn.as_object()) out[key] = value;
  out["ms"] = ms_since(t0);
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace telenano::app

// `telenano demo`: the headless main job (`make run` without the desktop app).
// A particles sample (thesis sizes), its simulated contact-mode scan written
// as OUT_DIR/demo-scan.gwy, the Nano Visulator's composite view of it (3-D,
// 2-D and synthetic OM image, rendered offscreen) as OUT_DIR/demo-views.png,
// then the file's `telenano info` JSON.
#include <filesystem>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/pictures/commands.hpp"
#include "app/cli/file_info.hpp"
#include "app/pictures/picture.hpp"
#include "app/pictures/picture_scene.hpp"
#include "app/cli/sample_files.hpp"
#include "app/cli/sample_options.hpp"
#include "app/edge/height_file.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"

namespace telenano::app {

int cmd_demo(const Argv& argv) {
  Args args("telenano demo", "[--out-dir DIR]",
            "The headless demo: simulate a contact-mode AFM scan of gold-coated latex particles on Si\n"
            "(docs/samples.md), write it as DIR/demo-scan.gwy (channel 0 the scan, 1 the true surface)\n"
            "and its views as DIR/demo-views.png (docs/visulator.md), and print\n"
            "{\"scan\": PATH, \"views\": {\"output\": PNG, ...}, \"info\": <telenano info of it>}.");
  args.option("--out-dir", "DIR", "folder for the results (default: out, created if missing)");
  if (!args.parse(argv)) return 0;
  const std::filesystem::path dir = args.str("--out-dir", "out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FileError(dir.string(), "cannot create the folder: " + ec.message());

  // The sample and its scan: the defaults of `telenano sample particles`.
  Args sample_args("telenano demo", "", "");
  add_sample_options(sample_args);
  sample_args.parse({"--mode", "contact"});
  const SimulatedSample simulated = simulate_sample("particles", sample_args);
  const std::string scan_path = (dir / "demo-scan.gwy").string();
  write_sample(simulated, scan_path);

  // The views as the app lays them out: the tip resting on the substrate
  // beside the largest particle, a line profile across that particle.
  const std::string views_path = (dir / "demo-views.png").string();
  json::Value views = nullptr;
  try {
    PictureInputs in = sample_inputs(simulated, "particles");
    PictureSettings settings;
    settings.view3d.show_particles = false;  // the scan shows them
    if (!simulated.sample.particles.empty()) {
      auto big = simulated.sample.particles.front();
      for (const auto& p : simulated.sample.particles)
        if (p.radius_m > big.radius_m) big = p;
      core::TipState tip;
      const double x = big.x_m - 1.6 * big.radius_m, y = big.y_m;
      tip.apex_m = {x, y, core::sample_bilinear(in.map, x, y)};
      tip.radius_m = in.tip_radius_m;
      in.scene.tip = tip;
      settings.view2d.profile_m = std::array<Eigen::Vector2d, 2>{Eigen::Vector2d(big.x_m - 2.5 * big.radius_m, big.y_m),
                                                                 Eigen::Vector2d(big.x_m + 2.5 * big.radius_m, big.y_m)};
    }
    PictureOptions picture;
    picture.view = PictureView::composite;
    views = render_picture(in, settings, picture, views_path);
    views["output"] = views_path;
    std::cerr << "telenano demo: wrote " << views_path << " (3-D view, 2-D view and synthetic OM image)\n";
  } catch (const std::runtime_error& e) {
    // No offscreen GL here: the scan is still the demo's result.
    std::cerr << "telenano demo: no picture (" << e.what() << ")\n";
  }

  json::Value out;
  out["scan"] = scan_path;
  out["views"] = views;
  out["info"] = file_info_json(edge::load_height_file(scan_path), scan_path);
  std::cerr << "telenano demo: wrote " << scan_path << " (simulated contact scan of " << simulated.sample.particles.size()
            << " latex particles; open it in Gwyddion or `telenano info`)\n";
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app

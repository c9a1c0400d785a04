// `telenano demo`: the headless main job (`make run` without the desktop app).
// A particles sample (thesis sizes), its simulated contact-mode scan written
// as OUT_DIR/demo-scan.gwy, then the file's `telenano info` JSON.
#include <filesystem>
#include <iostream>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/file_info.hpp"
#include "app/height_file.hpp"
#include "app/sample_files.hpp"
#include "app/sample_options.hpp"
#include "physics/error.hpp"

namespace telenano::app {

int cmd_demo(const Argv& argv) {
  Args args("telenano demo", "[--out-dir DIR]",
            "The headless demo: simulate a contact-mode AFM scan of gold-coated latex particles on Si\n"
            "(docs/samples.md), write it as DIR/demo-scan.gwy (channel 0 the scan, 1 the true surface)\n"
            "and print {\"scan\": PATH, \"info\": <telenano info of it>}.");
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

  json::Value out;
  out["scan"] = scan_path;
  out["info"] = file_info_json(load_height_file(scan_path), scan_path);
  std::cerr << "telenano demo: wrote " << scan_path << " (simulated contact scan of " << simulated.sample.particles.size()
            << " latex particles; open it in Gwyddion or `telenano info`)\n";
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app

// `telenano gui [FILE]` (and `telenano` with no arguments): the desktop app
// (app/gui/app.hpp). Without a display it says so in one line and names the
// headless commands. With --script it plays a scripted input sequence
// (app/gui/script.hpp) and prints a JSON summary (frames, fps, loop rate,
// misses) when the script ends.
#include <chrono>
#include <iostream>
#include <optional>
#include <thread>

#include <imgui.h>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/link_cli.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/gui/app.hpp"
#include "app/gui/mode_replay.hpp"
#include "app/gui/script.hpp"
#include "app/gui/window.hpp"
#include "haptics/link/link_types.hpp"
#include "haptics/session/recording.hpp"
#include "physics/core/error.hpp"

namespace telenano::app {

namespace {
const char* kHeadless =
    "the headless commands work without one: telenano demo, snapshot, teleop, replay (telenano --help lists all)";
}

int cmd_gui(const Argv& argv) {
  Args args("telenano gui",
            "[FILE] [--script FILE] [--mode tele-touch|tactile|viewer|push|training|push-3d|calibration] [--slave S | --observe HOST:PORT] [options]",
            "The desktop app: the Nano Visulator's 3-D view, 2-D view and OM panel, the virtual master and\n"
            "live plots, in training mode (virtual master, Nano Simulator, virtual sample) unless FILE opens\n"
            "the file viewer. Needs a display (X11); docs/user-guide.md walks through it.\n"
            "With --slave the teleoperation session drives a rig or a telenano slave-serve (the chooser in\n"
            "the tele-touch panel changes it); a slave that cannot be opened is refused in one line.\n"
            "With --observe the app shows a running slave-serve session (tip, force, master, sample) and\n"
            "commands nothing.");
  args.positional("FILE", "an AFM file to open in the file viewer", false)
      .option("--mode", "MODE", "tele-touch (default), tactile, viewer, push (task-based pushing), training (the course), push-3d (3-DOF tele-push) or calibration (the calibration wizard)")
      .option("--scenario", "NAME", "touch-si | touch-mica | tactile-grating | tactile-qdots (default: the mode's first)")
      .option("--script", "FILE", "play scripted input (keys, mouse, waits, screenshots), then quit; prints a JSON summary")
      .option("--record", "FILE.tnrec", "record the session from the start")
      .option("--replay", "FILE.tnrec", "open a recording in the views")
      .option("--replay-speed", "X", "replay speed, 0.1 to 100 (default 1)")
      .option("--width", "W", "window width in pixels (default 1600)")
      .option("--height", "H", "window height in pixels (default 1000)")
      .option("--out-dir", "DIR", "screenshots, recordings and exports (default out)")
      .option("--max-fps", "F", "frame-rate cap, 1 to 240 (default 60)")
      .option("--watchdog-periods", "N", "latch the watchdog fault when the loop wakes N periods late (default 5)")
      .flag("--no-realtime", "run the loop thread without asking for SCHED_FIFO");
  // The slave the teleoperation session drives (docs/rig.md, docs/network.md), or a session observed.
  add_slave_options(args, " (net://: a telenano slave-serve across the link, docs/network.md)");
  add_link_options(args);
  args.option("--observe", "HOST:PORT", "watch a telenano slave-serve's session, read-only (docs/network.md \"Observers\")");
  if (!args.parse(argv)) return 0;

  gui::GuiOptions options;
  if (!args.positionals().empty()) options.file = args.positional_at(0);
  options.mode = *gui::parse_mode(
      args.choice("--mode", options.file.empty() ? "tele-touch" : "viewer", {"tele-touch", "tactile", "viewer", "push", "training", "push-3d", "calibration"}));
  options.scenario = args.str("--scenario", "");
  options.record = args.str("--record", "");
  if (!options.record.empty()) haptics::check_recording_target(options.record);  // before any window opens
  options.replay = args.str("--replay", "");
  options.replay_speed = args.number("--replay-speed", 1, gui::kMinReplaySpeed, gui::kMaxReplaySpeed);
  options.out_dir = args.str("--out-dir", "out");
  options.session.realtime_priority = !args.has("--no-realtime");
  options.session.watchdog_periods = int(args.integer("--watchdog-periods", 5, 1, 1000));
  // The slave's text and options checked before any window opens (exit 2, one line).
  options.session.slave = slave_options(args);
  if (auto observe = args.opt_str("--observe")) {
    if (args.has("--slave") || args.has("--dry-run") || args.has("--rig-set"))
      args.fail("--observe drives no slave: --slave, --dry-run and --rig-set do not go with it");
    for (const char* o : {"--scheme", "--link-delay-ms", "--link-jitter-ms", "--link-loss", "--link-seed"})
      if (args.has(o)) args.fail(std::string(o) + " needs --slave net://HOST:PORT (an observer closes no loop)");
    const link::HostPort at = link::parse_host_port(*observe, "--observe");
    refuse_remote_without_key(args, at.host, "--observe");
    options.session.observe = *observe;
    options.session.link.key_file = args.opt_str("--key-file");
  } else if (const auto server = net_slave_address(options.session.slave.slave)) {
    if (args.has("--dry-run") || args.has("--rig-set")) args.fail("--dry-run and --rig-set apply to a rig, not to net://");
    refuse_remote_without_key(args, server->host, "--slave net://");
    options.session.link = link_options(args);
  } else {
    refuse_link_options_without_net(args);
  }
  const int width = int(args.integer("--width", 1600, 640, 8192));
  const int height = int(args.integer("--height", 1000, 480, 8192));
  const double max_fps = args.number("--max-fps", 60, 1, 240);
  std::optional<gui::ScriptPlayer> script;
  if (auto path = args.opt_str("--script")) script.emplace(gui::read_script(*path));

  // The window (one line and the headless commands when there is no display).
  std::unique_ptr<gui::GuiWindow> window;
  try {
    window = std::make_unique<gui::GuiWindow>("telenano", width, height, false);
  } catch (const gui::NoDisplay& e) {
    throw InputError(std::string(e.what()) + "; " + kHeadless);
  }
  gui::GuiApp app(*window, options);
  // A --slave that cannot be opened, or a session that cannot be observed,
  // ends here (the chooser shows a later failure in the app).
  if (args.has("--observe") && !app.session_error().empty())
    throw InputError("--observe " + options.session.observe + ": " + app.session_error());
  if (hardware_slave(args) && !app.session_error().empty())
    throw InputError("--slave " + options.session.slave.slave + ": " + app.session_error());
  // Scripted runs draw the mouse pointer (screenshots show where it acts).
  if (script) ImGui::GetIO().MouseDrawCursor = true;
  const gui::ScriptHooks hooks = app.script_hooks();

  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto frame_period = std::chrono::duration<double>(1.0 / max_fps);
  auto next_frame = t0;
  bool script_finished = false;
  while (!window->should_close() && !app.quit_requested()) {
    window->poll_events(0);
    window->begin_frame();
    const double now = std::chrono::duration<double>(clock::now() - t0).count();
    if (script && !script_finished) script_finished = !script->apply(now, ImGui::GetIO(), hooks);
    ImGui::NewFrame();
    app.frame(now);
    window->render();
    app.after_render();
    window->swap();
    if (script && script_finished) break;
    next_frame += std::chrono::duration_cast<clock::duration>(frame_period);
    const auto late = clock::now();
    if (next_frame < late) next_frame = late;
    std::this_thread::sleep_until(next_frame);
  }
  if (script) {
    std::cout << app.summary().dump() << "\n";
    if (!script->error().empty()) throw InputError(script->error());
  }
  return 0;
}

}  // namespace telenano::app

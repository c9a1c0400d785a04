// The desktop app in a real window under Xvfb (llvmpipe), driven by a
// scripted input sequence (`telenano gui --script`), with assertions on its
// screenshots, on the widget/readout JSON written beside each screenshot and
// on the loop statistics of its summary. One test runs the app twice (a
// live session, then the app replaying its recording) and checks each
// property in its own section: ctest runs every TEST in its own process, and
// the CI machine has 2 cores, so the window runs are shared, not repeated.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/edge/png_file.hpp"
#include "app/vision/frame_source.hpp"
#include "app/vision/om_camera.hpp"
#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/gui/window_run.hpp"

using namespace telenano;
namespace fs = std::filesystem;

namespace {

using test_gui::have_xvfb;
using test_gui::kXvfb;
using test_gui::read_json;

struct Rect {
  int x0, y0, x1, y1;
};

Rect widget(const json::Value& doc, const std::string& name) {
  const json::Value* w = doc.find("widgets")->find(name);
  if (!w) throw std::runtime_error("no widget " + name + " in the screenshot JSON");
  const auto& a = w->as_array();
  return {int(a[0].as_number()), int(a[1].as_number()), int(a[2].as_number()), int(a[3].as_number())};
}

double value(const json::Value& doc, const std::string& name) {
  const json::Value* v = doc.find("values")->find(name);
  if (!v) throw std::runtime_error("no value " + name);
  return v->is_bool() ? double(v->as_bool()) : v->as_number();
}

// Pixels of `r` for which `pred(r, g, b)` holds.
template <class Pred>
int count(const core::Image& img, Rect r, Pred pred) {
  int n = 0;
  for (int y = std::max(r.y0, 0); y < std::min(r.y1, img.height); ++y)
    for (int x = std::max(r.x0, 0); x < std::min(r.x1, img.width); ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (pred(int(p[0]), int(p[1]), int(p[2]))) ++n;
    }
  return n;
}

// The contact markers' amber (style.hpp colors::contact = 250,176,50) by its
// hue, so that the markers' 85 % alpha and edge blending over the dark plot
// still count; the series' red (g/r = 0.41), blue and the text do not.
bool amber(int r, int g, int b) { return r > 140 && g > 0.55 * r && g < 0.85 * r && b < 0.45 * r; }

// Writes `text` to DIR/NAME and plays it in the window under Xvfb (its
// out-dir DIR/out), with `more` options.
test_cli::Result play(const fs::path& dir, const std::string& name, const std::string& text,
                      const std::vector<std::string>& more = {}) {
  const fs::path script = dir / name;
  std::ofstream(script) << text;
  std::vector<std::string> args = {"gui", "--script", script.string(), "--out-dir", (dir / "out").string()};
  args.insert(args.end(), more.begin(), more.end());
  return test_cli::run(args, kXvfb);
}

// The pushing mode, `setup` lines, a wait, then calibrated and parked.
std::string calibrated_push(const std::string& setup, const char* wait_s) {
  return "do mode push\n" + setup + "wait " + wait_s + "\nclick @push_calibrate\nuntil push_calibrated 200\n";
}

// Run the plan to its end and take DIR/done.png.
std::string run_to_the_end(const fs::path& dir) {
  return "click @push_run\nuntil push_done 200\nwait 0.3\nscreenshot " + (dir / "done.png").string() + "\nquit\n";
}

// One scripted session: idle, then a press on the virtual master while
// recording, then a replay of that recording in the app.
struct GuiSession {
  void run() {
    dir_ = test_cli::scratch_dir("telenano-test-gui");
    const fs::path script = dir_ / "touch.txt";
    std::ofstream(script) << "# idle: the tip hovers 0.6 um above the grating\n"
                             "wait 2.0\n"
                             "screenshot " << (dir_ / "idle.png").string() << "\n"
                             "do record " << (dir_ / "session.tnrec").string() << "\n"
                             "# press: push down on the master (150 px: a 1.5 N finger) and hold\n"
                             "move @master 0.5 0.3\n"
                             "frames 1\n"
                             "down\n"
                             "frames 2\n"
                             "move @master 0.5 0.8\n"
                             "until contact 20\n"
                             "wait 1.0\n"
                             "up\n"
                             "wait 0.5\n"
                             "screenshot " << (dir_ / "pressed.png").string() << "\n"
                             "do record stop\n"
                             "quit\n";
    // The watchdog at 100 periods (not 5): on this shared machine a vCPU
    // preemption of a few ms latches it by design (force zeroed, stage held),
    // and the test is about the UI, not about the machine's scheduling.
    run_ = (test_cli::run({"gui", "--script", script.string(), "--out-dir", (dir_ / "out").string(), "--watchdog-periods", "100"},
                          kXvfb));
    const fs::path replay = dir_ / "replay.txt";
    // Then a mode picked in the top bar ends the replay (replay is a mode of its own).
    std::ofstream(replay) << "wait 2.0\nscreenshot " << (dir_ / "replay.png").string()
                          << "\nclick @mode_tactile\nwait 1.5\nscreenshot " << (dir_ / "after-replay.png").string()
                          << "\nquit\n";
    replay_run_ = (test_cli::run({"gui", "--replay", (dir_ / "session.tnrec").string(), "--replay-speed",
                                                      "5", "--script", replay.string(), "--out-dir", (dir_ / "out").string()},
                                                     kXvfb));
  }
  fs::path dir_;
  test_cli::Result run_, replay_run_;
};

}  // namespace

// The 3-D panel shows the surface (the gold colour map over most of it) and
// the tip's ball (light blue out of contact) where the app says it is.
void surface_and_tip_are_in_the_3d_panel(const fs::path& dir_) {
  const json::Value doc = read_json(dir_ / "idle.json");
  const core::Image img = edge::read_png((dir_ / "idle.png").string());
  ASSERT_EQ(img.width, 1600);
  const Rect view = widget(doc, "view3d");
  const int area = (view.x1 - view.x0) * (view.y1 - view.y0);
  ASSERT_GT(area, 200 * 200);
  // Gold: red well above blue (the background gradient is blue-grey).
  const int gold = count(img, view, [](int r, int, int b) { return r > b + 40; });
  EXPECT_GT(gold, area / 10) << "the surface should cover a good part of the 3-D panel";
  const auto& tip = doc.find("values")->find("tip_pixel_3d")->as_array();
  const int tx = int(tip[0].as_number()), ty = int(tip[1].as_number());
  EXPECT_TRUE(tx > view.x0 && tx < view.x1 && ty > view.y0 && ty < view.y1);
  const int blue = count(img, {tx - 8, ty - 8, tx + 9, ty + 9}, [](int r, int, int b) { return b > 170 && b > r + 40; });
  EXPECT_GT(blue, 10) << "the tip's light-blue ball should be drawn at (" << tx << ", " << ty << ")";
}

// A press on the virtual master brings the tip into contact: the force plot
// shows the contact event (amber marker lines) that the idle frame did not.
void press_on_the_master_shows_a_contact_event(const fs::path& dir_) {
  const json::Value idle = read_json(dir_ / "idle.json"), pressed = read_json(dir_ / "pressed.json");
  EXPECT_EQ(value(idle, "contact_events"), 0);
  EXPECT_GE(value(pressed, "contact_events"), 1);
  const core::Image before = edge::read_png((dir_ / "idle.png").string());
  const core::Image after = edge::read_png((dir_ / "pressed.png").string());
  EXPECT_EQ(count(before, widget(idle, "plot_forces_data"), amber), 0);
  EXPECT_GT(count(after, widget(pressed, "plot_forces_data"), amber), 30);
  // The recording of the press replays headless with its contact.
  const auto replay = test_cli::run({"replay", (dir_ / "session.tnrec").string()});
  ASSERT_EQ(replay.status, 0) << replay.err;
  const json::Value summary = json::parse(replay.out);
  EXPECT_GT(summary.find("samples")->as_number(), 1500);  // >= 1.5 s at 1 kHz
  EXPECT_TRUE(summary.find("complete")->as_bool());
  EXPECT_GE(summary.find("contact_events")->as_number(), 1);
}

// The graphics and loop readouts are on screen (text pixels in their
// rectangles in the status bar at the bottom) with sensible values.
void fps_and_loop_rate_readouts_are_present(const fs::path& dir_) {
  const json::Value doc = read_json(dir_ / "pressed.json");
  const core::Image img = edge::read_png((dir_ / "pressed.png").string());
  for (const char* name : {"fps", "loop_rate", "jitter", "misses", "faults"}) {
    const Rect r = widget(doc, name);
    EXPECT_GT(r.y0, img.height - 30) << name << " should be in the status bar";
    EXPECT_GT(count(img, r, [](int r_, int g, int b) { return r_ + g + b > 400; }), 15) << name << " shows no text";
  }
  EXPECT_GT(value(doc, "fps"), 1.0);
  EXPECT_EQ(value(doc, "loop_rate_hz"), 1000);
}

// While the UI drew, the loop kept its rate: ticks over its own clock and
// over the wall clock are the nominal rate, and deadline misses are rare
// (skipped periods after a miss would lower the tick count).
void loop_ran_at_its_rate_while_the_ui_drew(const test_cli::Result& run) {
  const json::Value s = json::parse(run.out);
  const json::Value& loop = *s.find("loop");
  const double ticks = loop.find("ticks")->as_number(), t = loop.find("loop_time_s")->as_number();
  EXPECT_GT(s.find("frames")->as_number(), 20) << "the UI should have drawn all along";
  ASSERT_GT(t, 4.0);
  // 2 % below nominal allows ~1 skipped period in 50, far more than a
  // healthy loop loses; the machine is shared, so no tighter.
  EXPECT_GT(ticks / t, 980) << loop.dump();
  EXPECT_GT(loop.find("measured_rate_hz")->as_number(), 950) << loop.dump();
  EXPECT_LT(loop.find("deadline_misses")->as_number(), 0.02 * ticks) << loop.dump();
}

// The app replays the recording in its views (here at 5x): the contact
// event comes back in the plots.
void app_replays_the_recording(const fs::path& dir_, const test_cli::Result& replay_run) {
  ASSERT_EQ(replay_run.status, 0) << replay_run.err;
  const json::Value doc = read_json(dir_ / "replay.json");
  EXPECT_EQ(value(doc, "replaying"), 1);
  EXPECT_GE(value(doc, "contact_events"), 1);
  // The recording's mode is the one shown, and the top bar says so.
  EXPECT_EQ(doc.find("values")->find("mode")->as_string(), "tele-touch");
  // Picking the tactile mode ended the replay: the live tactile session runs.
  const json::Value after = read_json(dir_ / "after-replay.json");
  EXPECT_EQ(value(after, "replaying"), 0);
  EXPECT_EQ(after.find("values")->find("mode")->as_string(), "tactile");
  EXPECT_GT(value(after, "loop_ticks"), 100);
}

TEST(GuiWindow, ScriptedSessionUnderXvfb) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)";
  GuiSession session;
  session.run();
  ASSERT_EQ(session.run_.status, 0) << session.run_.err;
  {
    SCOPED_TRACE("the surface and the tip are in the 3-D panel");
    surface_and_tip_are_in_the_3d_panel(session.dir_);
  }
  {
    SCOPED_TRACE("a press on the virtual master shows a contact event in the plot");
    press_on_the_master_shows_a_contact_event(session.dir_);
  }
  {
    SCOPED_TRACE("the fps and loop-rate readouts are present");
    fps_and_loop_rate_readouts_are_present(session.dir_);
  }
  {
    SCOPED_TRACE("the loop ran at its rate while the UI drew");
    loop_ran_at_its_rate_while_the_ui_drew(session.run_);
  }
  {
    SCOPED_TRACE("the app replays the recording");
    app_replays_the_recording(session.dir_, session.replay_run_);
  }
}

TEST(GuiNoDisplay, SaysSoInOneLineAndNamesTheHeadlessCommands) {
  const auto r = test_cli::run({"gui"}, "", "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("telenano demo"), std::string::npos) << r.err;
  // `telenano` alone is the same app.
  const auto bare = test_cli::run({}, "", "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(bare.status, 2);
  EXPECT_NE(bare.err.find("no display"), std::string::npos) << bare.err;
}

// The pushing mode (issue 7, App): calibrate, click a particle, click its
// target 4 um below it on the OM panel, run T3 at 5x real time; the plan and
// the live predictive display are drawn over the OM panel and the 3-D view,
// and the particle ends near the clicked target.
TEST(GuiWindow, PushingModeClickParticleClickTargetRun) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-push");
  // Particle 3 of the pushing mode's sample (seed 3) has a clear way down:
  // its screen rectangle is one diameter (2 um) wide, so fraction 2.5 is
  // 4 um below its centre. The clicks are real clicks on the OM panel.
  std::ostringstream script;
  script << calibrated_push("", "0.5") <<
                           "click @om_particle_3 0.7 0.35\n"
                           "wait 0.3\n"
                           "click @om_particle_3 0.5 2.5\n"
                           "wait 0.5\n"
                           "screenshot " << (dir / "planned.png").string() << "\n"
                           "do push speed 5\n"
                           "click @push_run\n"
                           "until push_predicted 100\n"
                           "wait 0.2\n"
                           "screenshot " << (dir / "pushing.png").string() << "\n"
                           "until push_done 200\n"
                           "wait 0.5\n"
                           "screenshot " << (dir / "pushed.png").string() << "\n"
                           "quit\n";
  const auto run = play(dir, "push.txt", script.str());
  ASSERT_EQ(run.status, 0) << run.err;

  // The plan: the click found the particle, the target is set, one move;
  // the overlay (tip, pick, target, plan arrow) is drawn: green plan and
  // red target pixels inside the OM image.
  const json::Value planned = read_json(dir / "planned.json");
  EXPECT_EQ(value(planned, "push_picks"), 1);
  EXPECT_EQ(value(planned, "push_plan_feasible"), 1);
  EXPECT_EQ(value(planned, "push_plan_moves"), 1);
  EXPECT_GE(value(planned, "push_overlay_items"), 4);
  const core::Image plan_img = edge::read_png((dir / "planned.png").string());
  const Rect om = widget(planned, "om_image");
  EXPECT_GT(count(plan_img, om, [](int r, int g, int b) { return g > 200 && r < 150 && b < 150; }), 20);
  EXPECT_GT(count(plan_img, om, [](int r, int g, int b) { return r > 200 && g < 120 && b < 120; }), 15);
  // Every particle of the frozen image is known (the sample has five), the
  // four not picked drawn neutral in the 3-D and 2-D views and avoided.
  EXPECT_EQ(value(planned, "push_seen"), 5);
  EXPECT_EQ(value(planned, "push_others"), 4);
  // The 2-D view of the flat, levelled substrate is the colour map's middle
  // (mid grey), not black: most of its image (about 236 px square here).
  const Rect v2 = widget(planned, "view2d");
  EXPECT_GT(count(plan_img, v2, [](int r, int g, int b) {
              return r > 90 && r < 170 && std::abs(r - g) <= 8 && std::abs(g - b) <= 8;
            }),
            20000);
  // The neutral rings (light grey, brighter than the substrate) on it.
  EXPECT_GT(count(plan_img, v2, [](int r, int g, int b) {
              return r > 190 && std::abs(r - g) <= 12 && std::abs(g - b) <= 16;
            }),
            40);
  // The calibrations' figures are shown (Eq. 7.14 residuals well under a pixel).
  const json::Value* cal = planned.find("values")->find("push_calibration");
  ASSERT_NE(cal, nullptr);
  EXPECT_LT(cal->find("frame")->find("rms_residual_px")->as_number(), 0.3);
  // The tip mark at the calibrated tip pixel (the thesis camera's tip at (320, 60)).
  const auto& tip = planned.find("values")->find("push_tip_px")->as_array();
  EXPECT_LT(std::hypot(tip[0].as_number() - 320, tip[1].as_number() - 60), 2.0);

  // Live: the predictive display's particle (orange) on the OM panel, the
  // pushed particle highlighted (green) in the 3-D view, the UI drawing.
  const json::Value pushing = read_json(dir / "pushing.json");
  EXPECT_EQ(value(pushing, "push_predicted"), 1);
  EXPECT_GT(value(pushing, "fps"), 1.0);
  const core::Image live = edge::read_png((dir / "pushing.png").string());
  EXPECT_GT(count(live, widget(pushing, "om_image"),
                  [](int r, int g, int b) { return r > 200 && g > 100 && g < 180 && b < 70; }),
            20);
  EXPECT_GT(count(live, widget(pushing, "view3d"), [](int r, int g, int b) { return g > 150 && g > r + 40 && g > b + 40; }),
            30);

  // After: the post-push image found it within 150 nm of the clicked target
  // (as `telenano assemble`: measured ~20-80 nm), and within 2 px on screen.
  const json::Value pushed = read_json(dir / "pushed.json");
  EXPECT_EQ(value(pushed, "push_done"), 1);
  EXPECT_EQ(value(pushed, "push_last_failed"), 0);
  EXPECT_EQ(value(pushed, "push_last_detected"), 1);
  EXPECT_LT(value(pushed, "push_last_error_m"), 150e-9);
  EXPECT_LT(value(pushed, "push_last_true_error_m"), 150e-9);
  EXPECT_LT(value(pushed, "push_last_model_vs_image_m"), 150e-9);
  const auto& goal = pushed.find("values")->find("push_last_goal_px")->as_array();
  const auto& seen = pushed.find("values")->find("push_last_detected_px")->as_array();
  EXPECT_LT(std::hypot(goal[0].as_number() - seen[0].as_number(), goal[1].as_number() - seen[1].as_number()), 2.0);
  EXPECT_GT(value(pushed, "push_fps_while_pushing"), 1.0);
  fs::remove_all(dir);
}

// Targets as a drawn line (Fig. 7.24): two particles clicked, a line dragged
// on the OM panel, the planner's two pushes run as fast as the rig goes.
TEST(GuiWindow, PushingModeTwoParticlesIntoADraggedLine) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-push-line");
  std::ostringstream script;
  script << calibrated_push("do push speed 0\ndo push targets line\n", "0.3") <<
                           "click @om_particle_3 0.6 0.4\n"
                           "wait 0.2\n"
                           "click @om_particle_1 0.5 0.5\n"
                           "wait 0.2\n"
                           "drag @om_particle_3 -2 2.5 3 2.5 0.5\n"
                           "wait 0.5\n"
                           "screenshot " << (dir / "line.png").string() << "\n" << run_to_the_end(dir);
  const auto run = play(dir, "line.txt", script.str());
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value line = read_json(dir / "line.json");
  EXPECT_EQ(value(line, "push_picks"), 2);
  EXPECT_EQ(value(line, "push_plan_feasible"), 1);
  EXPECT_EQ(value(line, "push_plan_moves"), 2);
  // The dragged line (red) and the plan (green) over the OM image.
  const core::Image img = edge::read_png((dir / "line.png").string());
  const Rect om = widget(line, "om_image");
  EXPECT_GT(count(img, om, [](int r, int g, int b) { return r > 200 && g < 120 && b < 120; }), 60);
  EXPECT_GT(count(img, om, [](int r, int g, int b) { return g > 200 && r < 150 && b < 150; }), 60);
  const json::Value done = read_json(dir / "done.json");
  EXPECT_EQ(value(done, "push_done"), 1);
  EXPECT_EQ(value(done, "push_legs_done"), 2);
  EXPECT_EQ(value(done, "push_last_failed"), 0);
  EXPECT_LT(value(done, "push_last_error_m"), 150e-9);
  EXPECT_LT(value(done, "push_last_true_error_m"), 150e-9);
  fs::remove_all(dir);
}

// Another source (issue 7: "frames from a camera ... or from a video file"):
// a video of the synthetic camera opened in the pushing mode; a click
// detects the particle on its frames (detection only: no rig behind it).
TEST(GuiWindow, PushingModeDetectsOnAVideoFile) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-push-video");
  const vision::OmCamera cam = vision::thesis_camera();
  const Eigen::Vector2d tip(15e-6, -3e-6), particle(14e-6, 12e-6);
  const std::vector<core::ParticleState> ps = {{{particle.x(), particle.y(), 1e-6}, 1e-6, 0, false}};
  const std::vector<core::Image> frames(3, vision::render_om_frame(cam, tip, ps));
  const fs::path video = dir / "om.avi";
  vision::write_video(video.string(), frames, 5);
  const Eigen::Vector2d truth = cam.pixel_of(particle, tip);
  std::ostringstream script;
  script << "do mode push\n"
                           "do push source file:" << video.string() << "\n"
                           "wait 0.5\n"
                           "click @om_image " << (truth.x() + 4) / cam.width << " " << (truth.y() - 3) / cam.height << "\n"
                           "wait 0.3\n"
                           "screenshot " << (dir / "video.png").string() << "\n"
                           "quit\n";
  const auto run = play(dir, "video.txt", script.str());
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value doc = read_json(dir / "video.json");
  EXPECT_EQ(doc.find("values")->find("push_source")->as_string(), "file:" + video.string());
  EXPECT_EQ(value(doc, "push_last_detection_found"), 1);
  const auto& px = doc.find("values")->find("push_last_detection_px")->as_array();
  // MJPG's blocks move the centre a little: within a pixel of the truth.
  EXPECT_LT(std::hypot(px[0].as_number() - truth.x(), px[1].as_number() - truth.y()), 1.0);
  EXPECT_NE(doc.find("values")->find("push_message")->as_string().find("detection only"), std::string::npos);
  EXPECT_EQ(value(doc, "push_picks"), 0);  // nothing to push with
  fs::remove_all(dir);
}

// A particle marked as an obstacle (right click) in the way: the plan is a
// detour of two legs around it, and both run.
TEST(GuiWindow, PushingModeDetoursAroundAnObstacle) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-push-detour");

  // Particle 4 lies about 3.4 diameters to the right of particle 0 on screen;
  // the target is 6 diameters to the right, behind it.
  std::ostringstream script;
  script << calibrated_push("do push speed 0\n", "0.3") <<
                           "click @om_particle_4 0.5 0.5 right\n"
                           "wait 0.2\n"
                           "click @om_particle_0 0.5 0.5\n"
                           "wait 0.2\n"
                           "click @om_particle_0 6.5 0.5\n"
                           "wait 0.5\n"
                           "screenshot " << (dir / "plan.png").string() << "\n" << run_to_the_end(dir);
  const auto run = play(dir, "detour.txt", script.str());
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value plan = read_json(dir / "plan.json");
  EXPECT_EQ(value(plan, "push_picks"), 2);  // the obstacle and the particle
  EXPECT_EQ(value(plan, "push_plan_feasible"), 1);
  EXPECT_EQ(value(plan, "push_plan_moves"), 1);
  const json::Value done = read_json(dir / "done.json");
  EXPECT_EQ(value(done, "push_legs_done"), 2);  // the detour's two legs
  EXPECT_EQ(value(done, "push_last_failed"), 0);
  EXPECT_LT(value(done, "push_last_error_m"), 150e-9);
  EXPECT_LT(value(done, "push_last_true_error_m"), 150e-9);
  fs::remove_all(dir);
}

// Picking in the 3-D view (render/pick.hpp): hovering the 3-D panel shows
// the surface point under the mouse; a click there without drag moves the
// tip to it (as a click on the 2-D view does) and leaves the camera as it
// was; a drag still orbits and moves nothing.
TEST(GuiWindow, ClickOnThe3dViewMovesTheTip) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-pick");
  std::ostringstream script;
  script << "wait 1.5\n"
                           "move @view3d 0.50 0.456\n"
                           "frames 3\n"
                           "screenshot " << (dir / "hover.png").string() << "\n"
                           "click @view3d 0.50 0.456\n"
                           "wait 1.5\n"
                           "screenshot " << (dir / "clicked.png").string() << "\n"
                           "drag @view3d 0.4 0.5 0.7 0.5 0.5\n"
                           "wait 0.5\n"
                           "screenshot " << (dir / "dragged.png").string() << "\n"
                           "quit\n";
  const auto run = play(dir, "pick.txt", script.str(), {"--watchdog-periods", "100"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value hover = read_json(dir / "hover.json"), clicked = read_json(dir / "clicked.json"),
                    dragged = read_json(dir / "dragged.json");
  const auto vec = [](const json::Value& doc, const std::string& name) {
    const json::Value* v = doc.find("values")->find(name);
    if (!v) throw std::runtime_error("no value " + name);
    std::vector<double> out;
    for (const auto& x : v->as_array()) out.push_back(x.as_number());
    return out;
  };
  const std::vector<double> pick = vec(hover, "pick_3d_m"), pitch = vec(hover, "map_pitch_m");
  const std::vector<double> tip0 = vec(hover, "tip_m"), tip1 = vec(clicked, "tip_m"), tip2 = vec(dragged, "tip_m");
  const double dx = std::max(pitch[0], pitch[1]);
  // The hovered point is on the map, and far enough from the tip for the move to show.
  EXPECT_GT(std::hypot(pick[0] - tip0[0], pick[1] - tip0[1]), 5 * dx);
  // The click moved the tip there (within two samples) and did not orbit.
  EXPECT_LT(std::hypot(tip1[0] - pick[0], tip1[1] - pick[1]), 2 * dx)
      << "tip at " << tip1[0] << ", " << tip1[1] << "; picked " << pick[0] << ", " << pick[1];
  EXPECT_EQ(value(clicked, "camera_azimuth_deg"), value(hover, "camera_azimuth_deg"));
  EXPECT_EQ(value(clicked, "camera_elevation_deg"), value(hover, "camera_elevation_deg"));
  // The pixel is on a ridge's top face (pale in the gold map; the grating's
  // ridges are 20 nm tall, the grooves at 0): the pick is on the top, not on
  // a wall, at the ridge's height.
  const Rect view = widget(hover, "view3d");
  const int cx = int(view.x0 + 0.50 * (view.x1 - view.x0)), cy = int(view.y0 + 0.456 * (view.y1 - view.y0));
  const core::Image img = edge::read_png((dir / "hover.png").string());
  EXPECT_GT(count(img, {cx - 12, cy - 12, cx - 4, cy - 4}, [](int r, int g, int) { return r > 200 && g > 180; }), 40)
      << "the point should be on a ridge's pale top face";
  EXPECT_EQ(value(hover, "pick_3d_on_wall"), 0);
  EXPECT_NEAR(pick[2], 20e-9, 2e-9);
  // A drag orbits and leaves the tip where it was.
  EXPECT_GT(std::abs(value(dragged, "camera_azimuth_deg") - value(clicked, "camera_azimuth_deg")), 5.0);
  EXPECT_LT(std::hypot(tip2[0] - tip1[0], tip2[1] - tip1[1]), 0.5 * dx);
}

// The script language is as strict as the command line (issue 11), and
// issue 13's crash lines are refused before the window opens: exit 2, one
// line naming the script and the line. A good line sets what it says.
TEST(GuiWindow, ScriptRefusesABadLineWithItsNumberAndRunsAGoodOne) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-script");
  for (const char* line : {"do camera nan 40 1", "do camera 30 40 0", "do camera 1e308 -1e308 1",
                           "do profile nan nan nan nan", "do finger 1.5x"}) {
    SCOPED_TRACE(line);
    const auto run = play(dir, "bad.txt", std::string("wait 0.2\n") + line + "\nquit\n");
    EXPECT_EQ(run.status, 2) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find((dir / "bad.txt").string() + ":2: "), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << "no window, so no summary: " << run.out;
  }
  const auto run = play(dir, "good.txt",
                        "wait 0.5\ndo camera 75 20 1.5\nwait 0.3\nscreenshot " + (dir / "camera.png").string() + "\nquit\n",
                        {"--watchdog-periods", "100"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value doc = read_json(dir / "camera.json");
  EXPECT_EQ(value(doc, "camera_azimuth_deg"), 75);
  EXPECT_EQ(value(doc, "camera_elevation_deg"), 20);
  fs::remove_all(dir);
}

// `--record` to a path no recording can be written to (a /proc file, a
// folder, a file in a folder that does not exist; issue 13: it exited 0
// having recorded nothing) is refused before the window opens: exit 2, one
// line naming the path, no screenshot taken, nothing in the out-dir.
TEST(GuiWindow, RecordToAnUnwritablePathIsRefusedBeforeTheWindowOpens) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-record");
  fs::create_directory(dir / "folder.tnrec");
  for (const std::string& target : std::vector<std::string>{"/proc/x.tnrec", (dir / "folder.tnrec").string(),
                                   (dir / "missing" / "x.tnrec").string()}) {
    SCOPED_TRACE(target);
    const auto run = play(dir, "shot.txt", "wait 0.2\nscreenshot " + (dir / "shot.png").string() + "\nquit\n",
                          {"--record", target});
    EXPECT_EQ(run.status, 2) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find(target + ": "), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << "no window, so no summary: " << run.out;
    EXPECT_FALSE(fs::exists(dir / "shot.png")) << "the window opened and ran the script";
    EXPECT_TRUE(!fs::exists(dir / "out") || fs::is_empty(dir / "out")) << "something was written to the out-dir";
  }
  EXPECT_FALSE(fs::exists(dir / "missing")) << "the missing folder was created";
  EXPECT_TRUE(fs::is_empty(dir / "folder.tnrec"));
  fs::remove_all(dir);
}

// The Training mode (issue 15): a trainee picks `touch` level 1, runs it with
// the virtual master (the finger's force held by `do finger`), sees the
// result card and their record. A steady 0.5 N press passes (the headless
// `train run` with the same force passes too, in the same time); a 5 N press
// breaks the tip and fails. Both attempts are in the SQLite record, and the
// guidance of the next attempt follows them (fades after the pass, back to
// full after the fail).
TEST(GuiWindow, TrainingModeRunsTouchWithTheMasterAndRecordsIt) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-train");
  const std::string db = (dir / "training.sqlite").string();
  std::ostringstream script;
  script << "do mode training\n"
            "do train db " << db << "\n"
            "do train trainee ada\n"
            "do train exercise touch 1\n"
            "do train guidance off\n"
            "wait 0.3\n"
            "screenshot " << (dir / "before.png").string() << "\n"
            "click @train_start\n"
            "frames 2\n"
            "do finger 0.5\n"
            "wait 1.5\n"
            "screenshot " << (dir / "live.png").string() << "\n"
            "until train_result 60\n"
            "frames 3\n"
            "screenshot " << (dir / "passed.png").string() << "\n"
            "do train start\n"
            "do finger 5\n"
            "until train_damage 30\n"
            "wait 0.3\n"
            "click @train_stop\n"
            "frames 3\n"
            "screenshot " << (dir / "failed.png").string() << "\n"
            "quit\n";
  const auto run = play(dir, "train.txt", script.str());
  ASSERT_EQ(run.status, 0) << run.err;

  // Before: the course's exercise and a new trainee (no attempts, full guidance).
  const json::Value before = read_json(dir / "before.json");
  EXPECT_EQ(before.find("values")->find("train_exercise")->as_string(), "touch");
  EXPECT_EQ(value(before, "train_attempts"), 0);
  EXPECT_EQ(value(before, "train_running"), 0);
  EXPECT_EQ(value(before, "train_next_guidance"), 1);
  // While it runs: the attempt's clock advances and the live readouts are there.
  const json::Value live = read_json(dir / "live.json");
  EXPECT_EQ(value(live, "train_running"), 1);
  EXPECT_GT(value(live, "train_t_s"), 0.2);
  EXPECT_EQ(value(live, "train_damage"), 0);

  // The pass: the card says so (its green text), the record has it, the
  // streak is 1 of 3 and the next attempt's guidance 1 - 1/3 (progress.hpp).
  const json::Value passed = read_json(dir / "passed.json");
  EXPECT_EQ(value(passed, "train_passed"), 1);
  EXPECT_EQ(value(passed, "train_damage_events"), 0);
  EXPECT_EQ(value(passed, "train_attempts"), 1);
  EXPECT_EQ(value(passed, "train_streak"), 1);
  EXPECT_NEAR(value(passed, "train_next_guidance"), 2.0 / 3.0, 1e-12);
  const core::Image pass_img = edge::read_png((dir / "passed.png").string());
  const auto green = [](int r, int g, int b) { return g > 170 && r < 150 && b < 150; };  // colors::ok
  EXPECT_GT(count(pass_img, widget(passed, "train_card"), green), 30);
  // The headless trainer with the same steady force: the same outcome in the
  // same time. The window steps the attempt a frame at a time and the finger
  // lands two frames after the start: at most 0.1 s (kMaxFrameStep_s) of
  // attempt a frame, so 0.3 s covers the offset.
  const fs::path hand = dir / "hand.csv";
  std::ofstream(hand) << "t_s,F_N\n0,0.5\n100,0.5\n";
  const auto cli = test_cli::run({"train", "run", "touch", "--operator", hand.string(), "--guidance", "off"});
  ASSERT_EQ(cli.status, 0) << cli.err;
  const json::Value headless = json::parse(cli.out, "train run");
  EXPECT_TRUE(headless.find("passed")->as_bool());
  EXPECT_NEAR(value(passed, "train_time_s"), headless.find("metrics")->find("time_s")->as_number(), 0.3);

  // The crash: the tip breaks, the attempt fails, the streak starts again
  // (full guidance next time), the card in the fault's red.
  const json::Value failed = read_json(dir / "failed.json");
  EXPECT_EQ(value(failed, "train_passed"), 0);
  EXPECT_GE(value(failed, "train_damage_events"), 1);
  EXPECT_EQ(value(failed, "train_attempts"), 2);
  EXPECT_EQ(value(failed, "train_streak"), 0);
  EXPECT_EQ(value(failed, "train_next_guidance"), 1);
  const core::Image fail_img = edge::read_png((dir / "failed.png").string());
  const auto red = [](int r, int g, int b) { return r > 200 && g < 110 && b < 100; };  // colors::fault
  EXPECT_GT(count(fail_img, widget(failed, "train_card"), red), 30);

  // The record, as `telenano train progress` reads it.
  const auto progress = test_cli::run({"train", "progress", "--trainee", "ada", "--db", db});
  ASSERT_EQ(progress.status, 0) << progress.err;
  const json::Value doc = json::parse(progress.out, "train progress");
  const auto& attempts = doc.find("attempts")->as_array();
  ASSERT_EQ(attempts.size(), 2u);
  EXPECT_TRUE(attempts[0].find("passed")->as_bool());
  EXPECT_FALSE(attempts[1].find("passed")->as_bool());
  EXPECT_GE(attempts[1].find("tip_damage_events")->as_number(), 1);
  for (const auto& a : attempts) {
    EXPECT_EQ(a.find("exercise")->as_string(), "touch");
    EXPECT_EQ(a.find("operator")->as_string(), "gui:virtual-master");
  }
}

// The 3-DOF loop on its own thread: ticks over its own (real-time) clock
// and over the last 2 s of wall time are the nominal 1 kHz while the window
// draws at a few to a few tens of frames a second (tens of ticks a frame;
// stepped by the UI thread, a slow frame under load ran fewer), deadline
// misses rare. The bounds are the tele-touch loop's (2 %, 5 %: a shared
// machine).
void three_dof_loop_keeps_its_rate(const json::Value& doc) {
  const double ticks = value(doc, "push3d_loop_ticks"), t = value(doc, "push3d_loop_time_s");
  ASSERT_GT(t, 4.0);
  EXPECT_GT(ticks / t, 980);
  EXPECT_GT(value(doc, "push3d_loop_measured_rate_hz"), 950);
  EXPECT_LT(value(doc, "push3d_deadline_misses"), 0.02 * ticks);
  EXPECT_EQ(value(doc, "push3d_latched_faults"), 0);
  const double fps = value(doc, "fps");
  EXPECT_GT(value(doc, "push3d_loop_measured_rate_hz") / fps, 10) << "fps " << fps;
}

// The 3-DOF push recorded in the app (Record while in the mode) holds every
// axis (its axes block) and replays in the mode: fed every recorded tick,
// the mode ends on the recorded last tick exactly (the tip, the particle,
// each axis' sensed and hand force, as `telenano replay` reads the file),
// with the push's one contact, the plot drawn from the ticks and the
// controls off and saying so.
void three_dof_push_replays_as_recorded(const fs::path& dir, const fs::path& recording) {
  const auto rp = test_cli::run({"replay", recording.string(), "-o", (dir / "replay.csv").string()});
  ASSERT_EQ(rp.status, 0) << rp.err;
  const json::Value file = json::parse(rp.out);
  EXPECT_EQ(file.find("mode")->as_string(), "push-3d");
  EXPECT_TRUE(file.find("complete")->as_bool());
  const double samples = file.find("samples")->as_number();
  EXPECT_GT(samples, 2000);  // seconds of session at 1 kHz
  EXPECT_EQ(file.find("axes_frames")->as_number(), samples);
  // The recorded last tick.
  std::ifstream csv(dir / "replay.csv");
  std::string header, line, last;
  std::getline(csv, header);
  while (std::getline(csv, line)) last = line;
  auto cells = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    return out;
  };
  const auto names = cells(header), row = cells(last);
  auto recorded = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return std::stod(row.at(i));
    throw std::runtime_error("no column " + name);
  };
  const json::Value doc = read_json(dir / "replayed.json");
  EXPECT_EQ(doc.find("values")->find("mode")->as_string(), "push-3d");
  EXPECT_EQ(value(doc, "replaying"), 1);
  EXPECT_EQ(value(doc, "push3d_replaying"), 1);
  EXPECT_EQ(value(doc, "push3d_replayed_ticks"), samples);
  EXPECT_EQ(value(doc, "push3d_tip_x_m"), recorded("tip_x_m"));
  EXPECT_EQ(value(doc, "push3d_tip_y_m"), recorded("tip_y_m"));
  EXPECT_EQ(value(doc, "push3d_particle_x_m"), recorded("p0_x_m"));
  EXPECT_EQ(value(doc, "push3d_particle_y_m"), recorded("p0_y_m"));
  for (const char* axis : {"x", "y", "z"}) {
    EXPECT_EQ(value(doc, std::string("push3d_F_s_") + axis + "_N"), recorded(std::string("axes_F_s_") + axis + "_N"))
        << axis;
    EXPECT_EQ(value(doc, std::string("push3d_F_m_") + axis + "_N"), recorded(std::string("axes_F_m_") + axis + "_N"))
        << axis;
    EXPECT_EQ(value(doc, std::string("push3d_x_m_") + axis + "_m"), recorded(std::string("axes_") + axis + "_m_m"))
        << axis;
  }
  EXPECT_EQ(value(doc, "push3d_pushes"), 1);
  EXPECT_GT(value(doc, "push3d_pushed_m"), 0.5e-6);
  doc.find("widgets")->find("push3d_replay_note") ? SUCCEED() : ADD_FAILURE() << "no replay note in the controls";
  // The plot follows the ticks: the felt x force's blue fills part of it.
  const core::Image img = edge::read_png((dir / "replayed.png").string());
  const auto blue = [](int r, int g, int b) { return b > 200 && g > 130 && g < 190 && r < 120; };
  EXPECT_GT(count(img, widget(doc, "plot_push3d"), blue), 100);
}

// The 3-DOF tele-push mode (issue 17): the script presses the tip down with
// the z arm and pulls the x and y arms toward a cursor beyond the particle
// (a spring hand on each arm, 200 N/m); the tip comes down, meets the
// particle at 45 deg and pushes it until the hands' forces fall to what the
// particle resists. At rest the FRS master feels alpha_f F_s on every axis
// (tau_m + F_m = 0, Eq. 5.7): the felt forces (the frame's mean) equal the
// hands' to 10 % (the deflection noise through the stiff in-plane
// directions, ~20 nN a tick, is ~0.05 N on a frame's mean of ~30 ticks or
// more, and the arm may still creep), each a few tenths of a newton. The
// script waits 5 s of the session's own time since the last cursor move
// (push3d_settled). The app records the session meanwhile and replays it
// at the end.
TEST(GuiWindow, ThreeDofPushModeMovesTheParticleAndFeelsTheForces) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-push3d");
  std::ostringstream script;
  const fs::path recording = dir / "push3d.tnrec";
  script << "do mode push-3d\n"
            "wait 0.3\n"
            "screenshot " << (dir / "start.png").string() << "\n"
            "do record " << recording.string() << "\n"
            "do push3d cursor 0 0 0.006\n"
            "wait 1.5\n"
            "do push3d cursor 0.0085 0.0085 0.006\n"
            "until push3d_particle_contact 120\n"
            "until push3d_settled 240\n"
            "screenshot " << (dir / "pushed.png").string() << "\n"
            "do record stop\n"
            // The recording played back in the mode, at 10x, to its end.
            "do replay " << recording.string() << " 10\n"
            "until push3d_replay_done 240\n"
            "wait 0.3\n"
            "screenshot " << (dir / "replayed.png").string() << "\n"
            "quit\n";
  // The watchdog at 100 periods, as in the tele-touch run (a vCPU preemption
  // of a few ms on this shared machine would latch it by design).
  const auto run = play(dir, "push3d.txt", script.str(), {"--watchdog-periods", "100"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value start = read_json(dir / "start.json");
  EXPECT_EQ(start.find("values")->find("push3d_controller")->as_string(), "frs");
  EXPECT_EQ(value(start, "push3d_particle_contact"), 0);
  const json::Value pushed = read_json(dir / "pushed.json");
  EXPECT_EQ(value(pushed, "push3d_contact"), 1);           // on the substrate
  EXPECT_EQ(value(pushed, "push3d_particle_contact"), 1);  // resting against the particle
  EXPECT_EQ(value(pushed, "push3d_pushes"), 1);
  EXPECT_GT(value(pushed, "push3d_pushed_m"), 0.5e-6);
  EXPECT_EQ(value(pushed, "push3d_faults"), 0);
  for (const char* axis : {"x", "y", "z"}) {
    const double hand = value(pushed, std::string("push3d_hand_") + axis + "_N"),
                 felt = value(pushed, std::string("push3d_felt_") + axis + "_N");
    EXPECT_GT(felt, 0.2) << axis;
    EXPECT_NEAR(felt / hand, 1.0, 0.10) << axis;
  }
  // The force display draws the felt forces in the slave's blue (style.hpp 80,160,240).
  const core::Image img = edge::read_png((dir / "pushed.png").string());
  const auto blue = [](int r, int g, int b) { return b > 200 && g > 130 && g < 190 && r < 120; };
  EXPECT_GT(count(img, widget(pushed, "push3d_forces"), blue), 150);
  // The OM frame cannot show the particle (under the beam's pointed end, 5 um
  // beyond the tip): its mark is drawn over it, in the slave's blue while pushed.
  EXPECT_GT(count(img, widget(pushed, "push3d_om_particle"), blue), 30);
  const Rect om = widget(pushed, "om"), mark = widget(pushed, "push3d_om_particle");
  EXPECT_TRUE(mark.x0 >= om.x0 && mark.x1 <= om.x1 && mark.y0 >= om.y0 && mark.y1 <= om.y1);
  EXPECT_EQ(value(pushed, "recording"), 1);
  EXPECT_EQ(value(pushed, "push3d_recording"), 1);
  {
    SCOPED_TRACE("the 3-DOF loop runs on its own thread at its rate, not at the frame rate");
    three_dof_loop_keeps_its_rate(pushed);
  }
  {
    SCOPED_TRACE("the app recorded the 3-DOF push and replays it: the replay ends on the recorded last tick");
    three_dof_push_replays_as_recorded(dir, recording);
  }
}

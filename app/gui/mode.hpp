// The desktop app's modes (tele-touch, surface tactile, file viewer,
// pushing, replay) behind one small interface. GuiApp (app/gui/app.hpp)
// keeps the window, the shared views, the top bar and the status bar; the
// active mode fills the rest of the frame: the controls on the left, the
// scene the views draw, what a click on the views means, the marks drawn
// over them, the plots below, its script actions and its readouts.
//
// Adding a mode (docs/architecture.md, "Adding a GUI mode"):
//   1. an enumerator in ModeKind and its row in kModeTable (mode.cpp);
//   2. a class deriving from GuiMode, in app/gui/mode_NAME.{hpp,cpp},
//      owning its state;
//   3. one line in GuiApp::GuiApp that constructs it.
// A mode with a top-bar button is also a `--mode` and a `do mode` name.
#pragma once

#include <imgui.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/gui/file_browser.hpp"
#include "app/gui/probe.hpp"
#include "app/gui/views.hpp"
#include "physics/core/scene.hpp"

namespace telenano::app::gui {

class Plot;
struct Fonts;

enum class ModeKind { touch, tactile, viewer, push, replay, train, push3d, calibrate };

// The mode's name in --mode, `do mode`, recordings and readouts
// ("tele-touch", "tactile", "viewer", "push", "replay", "training", "push-3d", "calibration").
const char* mode_name(ModeKind kind);
// The modes a user can pick (top bar, --mode, `do mode`), by name or alias
// ("touch", "file-viewer", "pushing"); nullopt for any other text.
std::optional<ModeKind> parse_mode(const std::string& name);
// Every name and alias parse_mode() accepts (for messages and script checks).
std::vector<std::string> mode_words();
// The top bar's label; nullptr for a mode that is not picked there (replay
// opens from its file).
const char* mode_button(ModeKind kind);
// The modes of the top bar, in its order.
const std::vector<ModeKind>& selectable_modes();

// The frame's clock: UI time, graphics rate, the last frame's length.
struct FrameClock {
  double now_s = 0, fps = 0, frame_ms = 0;
};

// What the app lends its modes: the window's fonts, the shared views, the
// probe, messages, the file browser, exports and the mode switch.
class ModeHost {
 public:
  virtual ~ModeHost() = default;
  virtual const Fonts& fonts() const = 0;
  virtual ViewPanel& views() = 0;
  virtual UiProbe& probe() = 0;
  virtual const FrameClock& clock() const = 0;
  // A message in the corner (scripted actions show only errors).
  virtual void toast(const std::string& text, bool error = false) = 0;
  // A plot's pending CSV or PNG export (its right-click menu), written now.
  virtual void export_plot(Plot& plot) = 0;
  // Open the file browser; `chosen` gets the path and returns "" or why it failed.
  virtual void browse(FileBrowser::Mode mode, const std::string& title, const std::filesystem::path& start,
                      std::vector<std::string> extensions, const std::string& file_name,
                      std::function<std::string(const std::filesystem::path&)> chosen) = 0;
  // Screenshots, recordings and exports go here.
  virtual const std::string& out_dir() const = 0;
  // Enter `kind` (the active mode leaves first; entering the active mode again re-enters it).
  virtual void switch_mode(ModeKind kind) = 0;
  virtual ModeKind active_mode() const = 0;
};

// The captions of the 2-D and OM panels and the share of the height the
// views take (the rest is the plots').
struct ModeLayout {
  std::string caption_2d = "2-D";
  std::string caption_om = "OM  optical microscope";
  float views_share = 0.58f;
};

// The status bar's middle fields when the mode has its own (a replay, the
// pushing rig): otherwise the bar shows the teleoperation loop's.
struct ModeStatus {
  std::string loop, clock;
};

class GuiMode {
 public:
  virtual ~GuiMode() = default;
  virtual ModeKind kind() const = 0;
  // The mode the top bar and the readouts name (a replay: the recorded one).
  virtual ModeKind shown_as() const { return kind(); }
  // Entering and leaving; the previous mode has left when enter() runs.
  virtual void enter() {}
  virtual void leave() {}
  // Once a frame, before anything is drawn: news from the mode's threads,
  // and the shared views set to what the mode shows (map, OM frame, overlays).
  virtual void pull() {}
  virtual void controls() = 0;                      // the left panel
  virtual core::Scene scene() const { return {}; }  // what the views draw this frame
  virtual void views_input(const ViewInput2D& /*input*/) {}
  virtual void overlay(ImDrawList* /*dl*/) {}       // marks over the drawn views
  virtual void plots(ImVec2 size) = 0;              // below the views
  virtual ModeLayout layout() const { return {}; }
  virtual std::optional<ModeStatus> status() const { return std::nullopt; }
  // A script action (`do NAME ARGS`) this mode owns, active or not: "" done,
  // else why it failed; nullopt when the action is not this mode's.
  virtual std::optional<std::string> action(const std::string& /*name*/, const std::vector<std::string>& /*args*/) {
    return std::nullopt;
  }
  // The mode's readouts for scripts and screenshots' JSON (active mode only).
  virtual void readouts(UiProbe& /*probe*/) const {}
  // A mode that runs a session of its own (the 3-DOF push) records it
  // itself: the top bar's Record, `do record` and --record come here first
  // (nullopt: the shared tele-touch session records; else "" or why not).
  virtual std::optional<std::string> start_recording(const std::string& /*path*/) { return std::nullopt; }
  virtual void stop_recording() {}
  // While it records: the file and the session time it holds [s].
  virtual std::optional<std::pair<std::string, double>> recording() const { return std::nullopt; }
};

}  // namespace telenano::app::gui

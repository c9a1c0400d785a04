#include "app/gui/script_actions.hpp"

#include <algorithm>
#include <functional>

#include "app/cli/calibration_run.hpp"
#include "app/cli/cli_args.hpp"
#include "app/gui/master_widget.hpp"
#include "app/gui/mode.hpp"
#include "app/gui/mode_replay.hpp"
#include "app/gui/training.hpp"
#include "app/tasks/push_workbench.hpp"
#include "app/vision/detect.hpp"
#include "app/vision/frame_source.hpp"
#include "app/vision/om_camera.hpp"
#include "render/camera.hpp"

namespace telenano::app::gui {

namespace {

// Numbers from argument `first` on (all the rest, or `count` of them), each
// within [min, max].
struct Numbers {
  std::size_t first = 0, count = 0;  // count 0: to the last argument
  double min = 0, max = 0;
};

struct ActionSpec {
  const char* name;
  const char* usage;               // the arguments, as the error says them
  std::size_t min_args, max_args;  // after the name
  std::vector<Numbers> numbers;
  // More checks (a choice among names, pairs of numbers): "" or why not.
  std::function<std::string(const std::vector<std::string>&)> check;
};

std::string one_of(const std::string& word, const std::vector<std::string>& allowed, const std::string& what) {
  if (std::find(allowed.begin(), allowed.end(), word) != allowed.end()) return "";
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return "'" + word + "' is not " + what + " (" + list + ")";
}

// Map fractions: 0 and 1 are the map's edges.
constexpr double kFractionMin = 0, kFractionMax = 1;
// The tactile path's speed: any positive speed up to 1 m/s (the panel then
// holds it within Eq. 5.6's limit).
constexpr double kPathSpeedMin_m_per_s = 1e-12, kPathSpeedMax_m_per_s = 1;

// `push` takes a sub-action first; its numbers are checked here.
std::string check_push(const std::vector<std::string>& a) {
  const std::string& sub = a[0];
  const auto args_for = [&](std::size_t n) -> std::string {
    if (a.size() == n + 1) return "";
    return "'push " + sub + "' takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s");
  };
  if (sub == "calibrate" || sub == "run" || sub == "abort" || sub == "clear" || sub == "restart") return args_for(0);
  if (sub == "method") {
    if (auto why = args_for(1); !why.empty()) return why;
    return vision::parse_detect_method(a[1]) ? "" : "push method needs " + vision::detect_method_list();
  }
  if (sub == "targets") {
    if (auto why = args_for(1); !why.empty()) return why;
    return one_of(a[1], {"pairs", "line"}, "a way to give targets");
  }
  if (sub == "speed") {
    if (auto why = args_for(1); !why.empty()) return why;
    const std::string why = number_problem(a[1], 0, tasks::PushWorkbench::kMaxSpeed);
    return why.empty() ? "" : "push speed (a factor on real time, 0: as fast as it runs): " + why;
  }
  if (sub == "source") {
    if (auto why = args_for(1); !why.empty()) return why;
    try {
      vision::FrameSourceSpec::parse(a[1]);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  return "unknown push action '" + sub + "' (calibrate, run, abort, clear, restart, method, targets, speed, source)";
}

// `train` takes a sub-action first (app/gui/mode_train.cpp); its arguments are checked here.
std::string check_train(const std::vector<std::string>& a) {
  const std::string& sub = a[0];
  const auto args_for = [&](std::size_t lo, std::size_t hi) -> std::string {
    if (a.size() >= lo + 1 && a.size() <= hi + 1) return "";
    return "'train " + sub + "' takes " + (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) +
           " argument" + (hi == 1 ? "" : "s");
  };
  if (sub == "start" || sub == "stop") return args_for(0, 0);
  if (sub == "trainee" || sub == "db") return args_for(1, 1);
  if (sub == "guidance") {
    if (auto why = args_for(1, 1); !why.empty()) return why;
    return one_of(a[1], {"auto", "on", "off"}, "a guidance");
  }
  if (sub == "answer") {
    if (auto why = args_for(1, 1); !why.empty()) return why;
    const std::string why = number_problem(a[1], 1, 6);
    return why.empty() ? "" : "train answer (the region, 1-based): " + why;
  }
  if (sub == "exercise") {
    if (auto why = args_for(1, 2); !why.empty()) return why;
    const std::string why = a.size() > 2 ? number_problem(a[2], 1, 20) : "";
    return why.empty() ? "" : "train exercise's level: " + why;
  }
  return "unknown train action '" + sub + "' (start, stop, exercise, trainee, db, guidance, answer)";
}

// `push3d` (app/gui/mode_push3d.cpp): master cursors within the arms'
// travel, targets as map fractions.
std::string check_push3d(const std::vector<std::string>& a) {
  const std::string& sub = a[0];
  const auto numbers = [&](std::size_t n, double lo, double hi) -> std::string {
    if (a.size() != n + 1) return "'push3d " + sub + "' takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s");
    for (std::size_t i = 1; i <= n; ++i)
      if (const std::string why = number_problem(a[i], lo, hi); !why.empty()) return "push3d " + sub + ": " + why;
    return "";
  };
  if (sub == "restart") return numbers(0, 0, 0);
  if (sub == "cursor") return numbers(3, -0.01, 0.01);
  if (sub == "z") return numbers(1, -0.01, 0.01);
  if (sub == "target") return numbers(2, kFractionMin, kFractionMax);
  if (sub == "controller") return a.size() == 2 ? one_of(a[1], {"vi", "frs"}, "a controller") : "'push3d controller' takes vi or frs";
  return "unknown push3d action '" + sub + "' (cursor, target, z, controller, restart)";
}

// `calibrate` (app/gui/mode_calibrate.cpp): run a kind, cancel, save, apply, name the cantilever.
std::string check_calibrate(const std::vector<std::string>& a) {
  const std::string& sub = a[0];
  const auto args_for = [&](std::size_t n) -> std::string {
    if (a.size() == n + 1) return "";
    return "'calibrate " + sub + "' takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s");
  };
  if (sub == "cancel" || sub == "apply") return args_for(0);
  if (sub == "save" || sub == "cantilever") return args_for(1);
  if (sub == "run") {
    if (auto why = args_for(1); !why.empty()) return why;
    std::vector<std::string> kinds;
    for (const auto& k : calibration_kinds()) kinds.emplace_back(k.name);
    return one_of(a[1], kinds, "a calibration");
  }
  return "unknown calibrate action '" + sub + "' (run, cancel, save, apply, cantilever)";
}

const std::vector<ActionSpec>& actions() {
  using Camera = render::OrbitCamera;
  static const std::vector<ActionSpec> table = {
      {"mode", "tele-touch|tactile|viewer|push|training|push-3d|calibration", 1, 1, {},
       [](const auto& a) { return one_of(a[0], mode_words(), "a mode"); }},
      {"scenario", "NAME", 1, 1, {}, [](const auto& a) { return one_of(a[0], training_scenarios(), "a scenario"); }},
      {"finger", "F_N", 1, 1, {{0, 1, -MasterWidget::kSensorRange_N, MasterWidget::kSensorRange_N}}, nullptr},
      {"release", "", 0, 0, {}, nullptr},
      {"reset-faults", "", 0, 0, {}, nullptr},
      {"record", "[FILE|stop]", 0, 1, {}, nullptr},
      {"replay", "FILE [SPEED]", 1, 2, {{1, 1, kMinReplaySpeed, kMaxReplaySpeed}}, nullptr},
      {"live", "", 0, 0, {}, nullptr},
      {"open", "FILE", 1, 1, {}, nullptr},
      {"path", "FX0 FY0 FX1 FY1 [FX2 FY2 ...]", 4, 64, {{0, 0, kFractionMin, kFractionMax}},
       [](const auto& a) { return a.size() % 2 ? "path needs pairs of map fractions (x0 y0 x1 y1 ...)" : ""; }},
      {"follow", "[SPEED_M_PER_S]", 0, 1, {{0, 1, kPathSpeedMin_m_per_s, kPathSpeedMax_m_per_s}}, nullptr},
      {"profile", "FX0 FY0 FX1 FY1", 4, 4, {{0, 4, kFractionMin, kFractionMax}}, nullptr},
      {"camera", "[AZIMUTH_DEG [ELEVATION_DEG [ZOOM]]]", 0, 3,
       {{0, 1, -Camera::kMaxAbsAzimuthDeg, Camera::kMaxAbsAzimuthDeg},
        {1, 1, Camera::kMinElevationDeg, Camera::kMaxElevationDeg},
        {2, 1, Camera::kMinZoom, Camera::kMaxZoom}},
       nullptr},
      {"controller", "vi|frs", 1, 1, {}, [](const auto& a) { return one_of(a[0], {"vi", "frs"}, "a controller"); }},
      {"slave", "SLAVE|disconnect", 1, 1, {}, nullptr},
      {"set", "KEY=VALUE...", 1, 64, {},
       [](const auto& a) -> std::string {
         for (const auto& kv : a)
           if (kv.find('=') == std::string::npos) return "set needs key=value, not '" + kv + "'";
         return "";
       }},
      {"push", "calibrate|run|abort|clear|restart|method M|targets pairs|line|speed X|source S", 1, 2, {}, check_push},
      {"params", "[hide]", 0, 1, {}, [](const auto& a) { return a.empty() ? "" : one_of(a[0], {"hide"}, "params' word"); }},
      {"param", "KEY VALUE", 2, 2, {}, nullptr},
      {"train", "start|stop|exercise ID [LEVEL]|trainee NAME|db FILE|guidance auto|on|off|answer K", 1, 3, {}, check_train},
      {"push3d", "cursor X_M Y_M Z_M|target FX FY|z Z_M|controller vi|frs|restart", 1, 4, {}, check_push3d},
      {"calibrate", "run deflection|spring-constant|stage|cancel|save FILE|apply|cantilever NAME", 1, 2, {}, check_calibrate},
  };
  return table;
}

}  // namespace

std::string check_action(const std::string& name, const std::vector<std::string>& args) {
  const auto& table = actions();
  const auto spec = std::find_if(table.begin(), table.end(), [&](const ActionSpec& s) { return name == s.name; });
  if (spec == table.end()) return "unknown action '" + name + "' (" + action_names() + ")";
  const std::string usage = std::string("'") + spec->name + (*spec->usage ? " " : "") + spec->usage + "'";
  if (args.size() < spec->min_args || args.size() > spec->max_args) {
    const std::string count = spec->min_args == spec->max_args
                                  ? std::to_string(spec->min_args)
                                  : std::to_string(spec->min_args) + " to " + std::to_string(spec->max_args);
    return usage + " takes " + count + " argument" + (spec->max_args == 1 ? "" : "s") + ", not " +
           std::to_string(args.size());
  }
  for (const Numbers& n : spec->numbers) {
    const std::size_t last = n.count ? std::min(args.size(), n.first + n.count) : args.size();
    for (std::size_t i = n.first; i < last; ++i)
      if (const std::string why = number_problem(args[i], n.min, n.max); !why.empty())
        return usage + ", argument " + std::to_string(i + 1) + ": " + why;
  }
  return spec->check ? spec->check(args) : "";
}

double action_number(const std::vector<std::string>& args, std::size_t i) {
  return i < args.size() ? parse_double(args[i]).value_or(0.0) : 0.0;
}

std::string action_names() {
  std::string names;
  for (const ActionSpec& s : actions()) names += (names.empty() ? "" : ", ") + std::string(s.name);
  return names;
}

}  // namespace telenano::app::gui

#include "app/gui/mode_calibrate.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/gui/mode_panel.hpp"
#include "app/gui/slave_chooser.hpp"
#include "app/gui/style.hpp"
#include "physics/core/error.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace {

using State = CalibrationWorker::State;

// About how long each procedure takes on the slave's clock (the 1 um start
// gap, Fig. 3.5's ramp to 7 V and back; 2 um off and settled before the
// burst; 2 x 8 steps of 80 ms): the progress bar's scale, not a deadline.
double expected_slave_s(CalibrationKind kind) {
  switch (kind) {
    case CalibrationKind::deflection: return 5.0;
    case CalibrationKind::spring_constant: return 0.3;
    case CalibrationKind::stage: return 1.5;
  }
  return 1.0;
}

const char* const kAxes[3] = {"x", "y", "z"};
const ImU32 kAxisColours[3] = {colors::slave, colors::surface, colors::master};

std::string si(double v, const char* unit, int digits = 4) { return core::format_si(v, unit, digits); }

// A step's heading (ImGui 1.86 has no SeparatorText).
void section(const char* title) {
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::TextColored({0.55f, 0.85f, 0.9f, 1.f}, "%s", title);
}

}  // namespace

CalibrateMode::CalibrateMode(ModeHost& host, SessionHost& session)
    : host_(host), session_(session), plot_("calibration", {"z", "m"}, {"V", "V"}) {
  plot_.export_dir = host.out_dir();
  std::snprintf(save_path_, sizeof save_path_, "%s",
                (std::filesystem::path(host.out_dir()) / "calibration.cal.json").string().c_str());
}

void CalibrateMode::enter() {
  // The slave is the wizard's while it is open: the teleoperation session lets it go.
  session_.set_held(true);
  session_.show_views(host_.views());
}

void CalibrateMode::leave() {
  // The slave goes back to the session: a running calibration stops first (the slave left safe).
  worker_.stop_and_join();
  session_.set_held(false);
}

void CalibrateMode::pull() {
  progress_ = worker_.progress();
  if (worker_.busy()) ++frames_while_running_;
  auto latest = worker_.outcome();
  if (latest != outcome_ && progress_.state == State::done) {
    outcome_ = std::move(latest);
    update_plot();
  }
  session_.show_views(host_.views());
}

// [SECTION] The steps ------------------------------------------------------------------

std::string CalibrateMode::run(CalibrationKind kind) {
  if (worker_.busy()) return "a calibration is running (cancel it first)";
  if (session_.observing()) return "observing: read-only, no slave to calibrate";
  kind_ = kind;
  const physics::Params params = session_.params().params();
  CalibrationSettings settings = default_calibration_settings(params);
  settings.cantilever = cantilever_;
  SlaveOptions slave = session_.slave_options();
  frames_while_running_ = 0;
  saved_.clear();
  save_error_.clear();
  worker_.start(kind, slave, params, settings);
  progress_ = worker_.progress();
  return "";
}

std::string CalibrateMode::save(const std::string& path) {
  if (!outcome_) return "no calibration to save yet (Run one first)";
  try {
    save_calibration(path, *outcome_);
    saved_ = path;
    save_error_.clear();
    host_.toast("saved the calibration to " + path);
    return "";
  } catch (const std::exception& e) {
    save_error_ = e.what();
    return save_error_;
  }
}

std::string CalibrateMode::apply() {
  if (saved_.empty()) return "save the calibration first (Apply drives the slave with the saved file)";
  const std::string text = session_.slave_text();
  const haptics::SlaveSpec spec = haptics::parse_slave_spec(text);
  if (spec.kind != haptics::SlaveKind::comedi && spec.kind != haptics::SlaveKind::nanonis)
    return "the " + text + " slave takes no calibration file (its constants are the parameter set's: edit them in Parameters)";
  // A file the slave applies by itself (beside its rig file, or its ?cal=) needs nothing more.
  std::string applied = text;
  if (!(progress_.beside && *progress_.beside == saved_) && spec.calibration != saved_) {
    if (!spec.calibration.empty()) return "the slave already names ?cal=" + spec.calibration + ": save there to apply";
    applied += (text.find('?') == std::string::npos ? "?cal=" : "&cal=") + saved_;
  }
  session_.choose_slave(applied);
  host_.toast("the session drives " + applied + " (Tele-touch starts it)");
  return "";
}

// [SECTION] The panel --------------------------------------------------------------------

void CalibrateMode::controls() {
  UiProbe& probe = host_.probe();
  mode_heading(host_.fonts(), "Calibration", "Sec. 3.1, Figs. 3.5, 3.17: a new cantilever, the stage",
               "Choose the slave and what to calibrate, Run, check the result against its data, then Save and Apply.");
  const bool busy = worker_.busy();
  // The slave: the session's (Connect here picks it for the wizard and, after it, the session).
  section("1  Slave");
  if (busy) ImGui::BeginDisabled();
  chooser_.draw(session_, probe);
  if (busy) ImGui::EndDisabled();

  // 1. What.
  section("2  Calibration");
  if (busy) ImGui::BeginDisabled();
  for (const CalibrationKindInfo& k : calibration_kinds()) {
    if (ImGui::RadioButton(k.name, kind_ == k.kind)) kind_ = k.kind;
    probe.item(std::string("calibration_kind_") + k.name);
  }
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("%s", calibration_info(kind_).what);
  ImGui::PopTextWrapPos();
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##cantilever", "cantilever name (default: the rig file's)", cantilever_, sizeof cantilever_);
  probe.item("calibration_cantilever");
  if (busy) ImGui::EndDisabled();

  // 2. Run, progress, cancel.
  section("3  Run");
  if (busy) ImGui::BeginDisabled();
  if (ImGui::Button("Run", {120, 0}))
    if (const std::string why = run(kind_); !why.empty()) host_.toast(why, true);
  if (busy) ImGui::EndDisabled();
  probe.item("calibration_run");
  ImGui::SameLine();
  if (!busy) ImGui::BeginDisabled();
  if (ImGui::Button("Cancel", {120, 0})) worker_.cancel();
  if (!busy) ImGui::EndDisabled();
  probe.item("calibration_cancel");
  if (progress_.state != State::idle) {
    const double fraction = progress_.state == State::done ? 1.0
                            : busy ? std::min(0.99, progress_.slave_time_s / expected_slave_s(progress_.kind))
                                   : 0.0;
    char label[96];
    std::snprintf(label, sizeof label, "%s  %.2f s on the slave", calibration_state_name(progress_.state),
                  progress_.slave_time_s);
    ImGui::ProgressBar(float(fraction), {-1, 0}, label);
    probe.item("calibration_progress");
    ImGui::PushTextWrapPos(0);
    if (progress_.state == State::failed)
      ImGui::TextColored({1.f, 0.45f, 0.35f, 1.f}, "%s", progress_.message.c_str());
    else if (!progress_.message.empty()) {
      const std::string backed = std::abs(progress_.backed_off_m) > 1e-9
                                     ? "; z backed off " + si(progress_.backed_off_m, "m", 3) : std::string();
      ImGui::TextDisabled("%s%s (%.1f s)", progress_.message.c_str(), backed.c_str(), progress_.wall_s);
    }
    ImGui::PopTextWrapPos();
  }

  // 3. The result.
  section("4  Result");
  result_panel();

  // 4. Save and apply.
  section("5  Save and apply");
  if (!outcome_ || busy) ImGui::BeginDisabled();
  if (progress_.beside && ImGui::Button("Use the file beside the rig"))
    std::snprintf(save_path_, sizeof save_path_, "%s", progress_.beside->c_str());
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##save_path", save_path_, sizeof save_path_);
  probe.item("calibration_save_path");
  if (ImGui::Button("Save", {120, 0}))
    if (const std::string why = save(save_path_); !why.empty()) host_.toast(why, true);
  probe.item("calibration_save");
  ImGui::SameLine();
  if (ImGui::Button("Apply", {120, 0}))
    if (const std::string why = apply(); !why.empty()) host_.toast(why, true);
  probe.item("calibration_apply");
  if (!outcome_ || busy) ImGui::EndDisabled();
  ImGui::PushTextWrapPos(0);
  if (!saved_.empty()) ImGui::TextDisabled("saved to %s", saved_.c_str());
  if (!save_error_.empty()) ImGui::TextColored({1.f, 0.45f, 0.35f, 1.f}, "%s", save_error_.c_str());
  ImGui::PopTextWrapPos();
}

void CalibrateMode::result_panel() {
  if (!outcome_) {
    ImGui::TextDisabled("no calibration yet");
    return;
  }
  const CalibrationOutcome& o = *outcome_;
  const json::Value* date = o.result.find("date");
  ImGui::TextDisabled("%s, %s", calibration_info(o.kind).name, date && date->is_string() ? date->as_string().c_str() : "");
  ImGui::PushFont(host_.fonts().mono);
  if (o.deflection) {
    const auto& c = *o.deflection;
    ImGui::Text("S     = %.3f ± %.3f nm/V", c.S_m_per_V * 1e9, c.S_uncertainty_m_per_V * 1e9);
    ImGui::Text("V_off = %s", si(c.V_off_V, "V", 3).c_str());
    ImGui::TextDisabled("%zu points in hard contact, rms %s", c.points_used, si(c.rms_residual_m, "m", 2).c_str());
  }
  if (o.spring) {
    const auto& c = *o.spring;
    ImGui::Text("k_c = %.4g ± %.2g N/m", c.k_c_N_per_m, c.k_c_uncertainty_N_per_m);
    ImGui::TextDisabled("f_r %s  Q %.0f  (%zu samples at %s)", si(c.fit.f0_Hz, "Hz", 4).c_str(), c.fit.quality_factor,
                        c.samples, si(c.rate_hz, "S/s", 3).c_str());
  }
  if (o.stage)
    for (std::size_t a = 0; a < 3; ++a) {
      const auto& s = o.stage->axes[a];
      ImGui::Text("%s  %5.1f ms  overshoot %4.1f %%", kAxes[a], s.settling_time_s * 1e3, s.overshoot * 100);
      ImGui::SameLine();
      ImGui::TextDisabled("(Fig. 3.17: %.0f ms)", kThesisSettlingTime_s[a] * 1e3);
    }
  ImGui::PopFont();
  host_.probe().item("calibration_result");
}

// [SECTION] The plot of the data ------------------------------------------------------------

void CalibrateMode::update_plot() {
  plot_.series.clear();
  plot_.markers.clear();
  const CalibrationOutcome& o = *outcome_;
  if (o.deflection) {
    const auto& c = *o.deflection;
    PlotSeries s{"deflection V(z)", "deflection_V", colors::slave, {}, c.deflection_V, false, true};
    for (double z : c.z_m) s.x.push_back(z - c.approach.contact_z_m);
    plot_.series.push_back(std::move(s));
    plot_.set_labels("approach-retract on a hard surface (Fig. 3.5): S = " + si(c.S_m_per_V, "m/V", 4),
                     {"z − contact", "m"}, {"V", "V"});
  }
  if (o.spring) {
    PlotSeries measured{"measured", "log10_psd_V2_per_Hz", colors::slave, o.band_frequency_Hz, {}, false, true};
    PlotSeries fit{"fit: oscillator + floor", "log10_fit_V2_per_Hz", colors::master, o.band_frequency_Hz, {}};
    for (double p : o.band_psd_V2_per_Hz) measured.y.push_back(std::log10(p));
    for (double p : o.band_fit_V2_per_Hz) fit.y.push_back(std::log10(p));
    plot_.series = {measured, fit};
    plot_.markers.push_back({o.spring->fit.f0_Hz, colors::contact, "f_r"});
    plot_.set_labels("thermal noise of the free cantilever: k_c = " + si(o.spring->k_c_N_per_m, "N/m", 4) +
                         "  (log10 of the PSD in V²/Hz)",
                     {"f", "Hz"}, {"log10 PSD", ""});
  }
  if (o.stage) {
    // The settling times as lines in the axes' colours (named in the title: x and y settle within a ms).
    std::string settled;
    for (std::size_t a = 0; a < 3; ++a) {
      const auto& s = o.stage->axes[a];
      plot_.series.push_back({kAxes[a], std::string(kAxes[a]) + "_m", kAxisColours[a], s.t_s, s.position_m});
      plot_.markers.push_back({s.settling_time_s, kAxisColours[a], ""});
      settled += std::string(a ? ", " : "") + kAxes[a] + " " + si(s.settling_time_s, "s", 3);
    }
    plot_.set_labels("stage steps (Fig. 3.17), averaged over " + std::to_string(o.stage_repeats) + ": settled (2 %) " + settled,
                     {"t", "s"}, {"position", "m"});
  }
  plot_.follow = true;
}

void CalibrateMode::plots(ImVec2 size) {
  if (!outcome_) {
    ImGui::TextDisabled("The data the calibration comes from shows here when it is done.");
    return;
  }
  plot_.draw("##calibration", size);
  host_.probe().rect("calibration_plot", plot_.rect());
  host_.probe().rect("calibration_plot_data", plot_.data_rect());
  host_.export_plot(plot_);
}

// [SECTION] Status, actions, readouts ----------------------------------------------------------

std::optional<ModeStatus> CalibrateMode::status() const {
  ModeStatus s;
  const char* what = calibration_info(progress_.kind).name;
  char clock[64];
  std::snprintf(clock, sizeof clock, "slave time %.2f s  wall %.1f s", progress_.slave_time_s, progress_.wall_s);
  switch (progress_.state) {
    case State::idle: s.loop = "calibration: ready"; break;
    case State::opening: s.loop = std::string("calibration: opening ") + progress_.slave; break;
    case State::running: s.loop = std::string("calibration: ") + what + " running on " + progress_.slave; break;
    case State::done: s.loop = std::string("calibration: ") + what + " done"; break;
    case State::failed: s.loop = std::string("calibration: ") + what + " failed"; break;
    case State::cancelled: s.loop = std::string("calibration: ") + what + " cancelled"; break;
  }
  if (progress_.state != State::idle) s.clock = clock;
  return s;
}

std::optional<std::string> CalibrateMode::action(const std::string& name, const std::vector<std::string>& args) {
  if (name != "calibrate") return std::nullopt;
  if (host_.active_mode() != ModeKind::calibrate) host_.switch_mode(ModeKind::calibrate);
  const std::string& sub = args[0];
  if (sub == "run") return run(*parse_calibration_kind(args[1]));
  if (sub == "cancel") {
    worker_.cancel();
    return "";
  }
  if (sub == "save") {
    std::snprintf(save_path_, sizeof save_path_, "%s", args[1].c_str());
    return save(args[1]);
  }
  if (sub == "apply") return apply();
  if (sub == "cantilever") {
    std::snprintf(cantilever_, sizeof cantilever_, "%s", args[1].c_str());
    return "";
  }
  return "unknown calibrate action '" + sub + "'";
}

void CalibrateMode::readouts(UiProbe& probe) const {
  probe.value("calibration_state", calibration_state_name(progress_.state));
  probe.value("calibration_running", progress_.state == State::opening || progress_.state == State::running);
  probe.value("calibration_finished",
              progress_.state == State::done || progress_.state == State::failed || progress_.state == State::cancelled);
  probe.value("calibration_kind", calibration_info(progress_.kind).name);
  probe.value("calibration_slave_time_s", progress_.slave_time_s);
  probe.value("calibration_wall_s", progress_.wall_s);
  probe.value("calibration_message", progress_.message);
  probe.value("calibration_backed_off_m", progress_.backed_off_m);
  probe.value("calibration_frames_while_running", frames_while_running_);
  probe.value("calibration_saved", saved_);
  if (!outcome_) return;
  const CalibrationOutcome& o = *outcome_;
  probe.value("calibration_points", static_cast<unsigned long long>(plot_.series.empty() ? 0 : plot_.series[0].x.size()));
  if (o.deflection) {
    probe.value("calibration_S_m_per_V", o.deflection->S_m_per_V);
    probe.value("calibration_S_uncertainty_m_per_V", o.deflection->S_uncertainty_m_per_V);
    probe.value("calibration_V_off_V", o.deflection->V_off_V);
  }
  if (o.spring) {
    probe.value("calibration_k_c_N_per_m", o.spring->k_c_N_per_m);
    probe.value("calibration_k_c_uncertainty_N_per_m", o.spring->k_c_uncertainty_N_per_m);
    probe.value("calibration_f_r_Hz", o.spring->fit.f0_Hz);
  }
  if (o.stage)
    for (std::size_t a = 0; a < 3; ++a) {
      probe.value(std::string("calibration_") + kAxes[a] + "_settling_time_s", o.stage->axes[a].settling_time_s);
      probe.value(std::string("calibration_") + kAxes[a] + "_overshoot", o.stage->axes[a].overshoot);
    }
}

}  // namespace telenano::app::gui

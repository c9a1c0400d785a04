#include "app/gui/mode_replay.hpp"

#include <filesystem>

#include "app/gui/script_actions.hpp"
#include "physics/core/error.hpp"

namespace telenano::app::gui {

namespace fs = std::filesystem;

ReplayMode::ReplayMode(ModeHost& host, SessionHost& session, GuiMode& touch, GuiMode& tactile, Push3dMode& push3d)
    : host_(host), session_(session), touch_(touch), tactile_(tactile), push3d_(push3d), recorded_(&touch) {}

std::string ReplayMode::open(const std::string& path) {
  std::unique_ptr<haptics::Recording> rec;
  try {
    rec = std::make_unique<haptics::Recording>(haptics::read_recording(path));
  } catch (const FileError& e) {
    return e.what();
  }
  if (rec->samples.empty()) return path + ": the recording holds no samples";
  if (haptics::is_push3d_recording(*rec)) {  // the 3-DOF push mode plays its own ticks
    if (recorded_ != &push3d_) leave();      // the replay shown so far ends
    session_.stop();
    if (const std::string why = push3d_.begin_replay(*rec); !why.empty()) return path + ": " + why;
    recorded_ = &push3d_;
    push3d_.show_views();
    return start(std::move(rec), path);
  }
  if (recorded_ == &push3d_) push3d_.end_replay();
  // The views of the recorded scenario; the live session stops meanwhile.
  const json::Value* scenario = rec->header.find("scenario");
  const json::Value* mode = rec->header.find("mode");
  const json::Value* alpha_p = rec->header.find("alpha_p");
  const std::string why = session_.begin_replay(scenario && scenario->is_string() ? scenario->as_string() : "",
                                                alpha_p && alpha_p->is_number() ? std::optional(alpha_p->as_number())
                                                                                : std::nullopt);
  if (!why.empty()) return why;
  // A recording replays a teleoperation mode.
  const std::optional<ModeKind> kind = mode && mode->is_string() ? parse_mode(mode->as_string()) : std::nullopt;
  recorded_ = kind == ModeKind::tactile ? &tactile_ : &touch_;
  session_.show_views(host_.views());  // the recorded scenario's sample, now
  return start(std::move(rec), path);
}

std::string ReplayMode::start(std::unique_ptr<haptics::Recording> rec, const std::string& path) {
  if (!rec->tail.empty()) host_.toast("recording ends early: " + rec->tail, true);
  recording_ = std::move(rec);
  path_ = path;
  next_ = 0;
  t_s_ = recording_->samples.front().t_s;
  wall_s_ = host_.clock().now_s;
  paused_ = false;
  return "";
}

void ReplayMode::enter() {
  if (recorded_ == &push3d_) push3d_.show_views();  // after the previous mode's leave()
}

void ReplayMode::leave() {
  recording_.reset();
  if (recorded_ == &push3d_) {
    push3d_.end_replay();
    push3d_.leave();
  } else {
    session_.end_replay();
  }
}

void ReplayMode::readouts(UiProbe& probe) const {
  if (recorded_ == &push3d_) push3d_.readouts(probe);
}

void ReplayMode::pull() {
  if (recording_) {
    const double now_s = host_.clock().now_s;
    const double dt = now_s - wall_s_;
    wall_s_ = now_s;
    if (!paused_) t_s_ += dt * speed_;
    const auto& samples = recording_->samples;
    if (recorded_ == &push3d_) {
      push3d_.replay_until(t_s_);
      while (next_ < samples.size() && samples[next_].t_s <= t_s_) ++next_;
    } else {
      const bool along_path = recorded_->kind() == ModeKind::tactile;
      while (next_ < samples.size() && samples[next_].t_s <= t_s_) session_.replay_row(samples[next_++], along_path);
      session_.trim_history();
    }
    if (next_ >= samples.size()) t_s_ = samples.back().t_s, paused_ = true;
  }
  recorded_->pull();
}

void ReplayMode::controls() {
  if (recording_) {
    const auto& samples = recording_->samples;
    const double t0 = samples.front().t_s, t1 = samples.back().t_s;
    ImGui::PushStyleColor(ImGuiCol_ChildBg, IM_COL32(40, 52, 70, 255));
    ImGui::BeginChild("##replay", {0, 118}, true);
    ImGui::TextUnformatted(("Replaying " + fs::path(path_).filename().string()).c_str());
    ImGui::ProgressBar(float((t_s_ - t0) / std::max(t1 - t0, 1e-9)), {-1, 0},
                       (std::to_string(int(t_s_ - t0)) + " / " + std::to_string(int(t1 - t0)) + " s").c_str());
    for (double speed : {1.0, 2.0, 5.0, 10.0}) {
      char label[16];
      std::snprintf(label, sizeof label, "%g×", speed);
      const bool active = speed_ == speed;
      if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_TabActive));
      if (ImGui::Button(label)) speed_ = speed;
      if (active) ImGui::PopStyleColor();
      ImGui::SameLine();
    }
    if (ImGui::Button(paused_ ? "Play" : "Pause")) paused_ = !paused_;
    ImGui::SameLine();
    if (ImGui::Button("Restart")) {
      next_ = 0, t_s_ = t0, paused_ = false;
      if (recorded_ == &push3d_) push3d_.replay_restart();
      else session_.replay_restart();
    }
    const bool back = ImGui::Button("Back to live", {-1, 0});
    host_.probe().item("back_to_live");
    ImGui::EndChild();
    ImGui::PopStyleColor();
    if (back) return host_.switch_mode(recorded_->kind());
  }
  recorded_->controls();
}

std::optional<ModeStatus> ReplayMode::status() const {
  char loop[48], clock[48];
  std::snprintf(loop, sizeof loop, "loop: replay %.3g×", speed_);
  std::snprintf(clock, sizeof clock, "t = %.2f s", t_s_);
  return ModeStatus{loop, clock};
}

std::optional<std::string> ReplayMode::action(const std::string& name, const std::vector<std::string>& args) {
  if (name == "replay") {
    speed_ = args.size() > 1 ? action_number(args, 1) : 1.0;
    const std::string why = open(args[0]);
    if (why.empty() && host_.active_mode() != ModeKind::replay) host_.switch_mode(ModeKind::replay);
    return why;
  }
  if (name == "live") {
    if (host_.active_mode() == ModeKind::replay) host_.switch_mode(recorded_->kind());
    return "";
  }
  return std::nullopt;
}

}  // namespace telenano::app::gui

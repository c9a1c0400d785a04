// [SECTION] Pushing (thesis Sec. 7.5.2, issue 7): the OM panel is a touch
// panel. The operator calibrates the rig (Eq. 7.14 frame, surface tilt, tip
// position of Eq. 7.15, T1), clicks a particle (detected by the chosen
// method), clicks its target (or drags a line of targets), sees the plan
// (order, approach side, detours) over the image and runs T3 for every leg.
// During a push the modelled particle position (the predictive display) is
// animated in the 3-D, 2-D and OM views; after it, the post-push image says
// where the particle went. The engine is app/tasks/push_workbench.hpp (a worker
// thread: the UI keeps drawing while the rig runs).
#include <algorithm>
#include <cmath>

#include "app/gui/app.hpp"
#include "app/gui/style.hpp"
#include "app/gui/window.hpp"
#include "physics/core/error.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

using Eigen::Vector2d;

namespace {

// Overlay colours (as app/vision/overlay.hpp marks the CLI's pictures).
constexpr ImU32 kPick = IM_COL32(40, 200, 255, 255), kTarget = IM_COL32(255, 70, 70, 255),
                kPlan = IM_COL32(90, 255, 90, 255), kPredicted = IM_COL32(255, 140, 0, 255),
                kHxy = IM_COL32(200, 80, 255, 255), kTip = IM_COL32(255, 255, 255, 230),
                kDetected = IM_COL32(255, 235, 60, 255);

std::string nm(double m) { return core::format_si(m, "m", 3); }

const char* kSpeedLabels[] = {"1× real time", "5× real time", "20× real time", "as fast as it runs"};
const double kSpeeds[] = {1, 5, 20, 0};

// The substrate alone, levelled (the calibrated tilt is what T3 follows;
// drawn, 0.3 degrees over 30 um would fill Eq. 4.3's z range). The
// particles are the scene's spheres, at their image or model positions.
core::HeightMap substrate_map(const physics::VirtualSample& sample) {
  const core::HeightMap& s = sample.surface;
  core::HeightMap m(64, 64, s.xreal_m, s.yreal_m);
  m.xoff_m = s.xoff_m, m.yoff_m = s.yoff_m;
  m.title = "substrate (levelled)";
  return m;
}

}  // namespace

// [SECTION] Entering, leaving, restarting ---------------------------------------------

void GuiApp::push_enter() {
  replay_.reset();  // a recording replays a teleoperation mode, not this one
  stop_session();  // the teleoperation loop has nothing to do here
  have_snap_ = false;
  training_views_shown_ = false;
  if (!push_ || push_->spent()) push_restart();
  if (push_) views_->set_map(push_map_, push_frame_);
  // Eq. 4.3 with z at the lateral scale (xy_range 3 over 30 um): the
  // particles are round, the tip's height above the substrate true.
  views_->view3d.z_range = 0.2;
  views_->om_large = true;
  views_->view2d.color_bar = false;  // a levelled, flat substrate
}

void GuiApp::push_leave() {
  if (push_ && push_->busy()) push_->abort();
  training_views_shown_ = false;
  views_->view3d.z_range = render::View3DSettings{}.z_range;
  views_->om_large = false;
  views_->view2d.color_bar = render::View2DSettings{}.color_bar;
}

void GuiApp::push_restart() {
  push_.reset();
  push_picks_.clear();
  push_pick_m_.clear();
  push_seen_px_.clear(), push_other_px_.clear(), push_other_m_.clear();
  push_plan_.reset();
  push_plan_px_.clear();
  push_pending_ = -1;
  push_legs_seen_ = 0;
  push_ran_ = push_was_busy_ = false;
  push_last_detection_.reset();
  push_line_px_.reset();
  push_frame_serial_ = 0;
  push_fps_sum_ = 0, push_fps_frames_ = 0, push_om_frames_ = 0, push_om_seconds_ = 0;
  try {
    push_ = std::make_unique<tasks::PushWorkbench>(tasks::pushing_mode_setup());
    push_->set_speed(push_speed_);
    push_map_ = substrate_map(push_->setup().sample);
    push_live_ = push_->live();
    std::uint64_t serial = 0;
    if (push_->frame_if_new(0, push_frame_, serial)) push_frame_serial_ = serial;
    push_message_ = "Calibrate the rig, then click a particle on the OM panel.";
    push_message_error_ = false;
  } catch (const std::exception& e) {
    push_.reset();
    push_message_ = std::string("the virtual rig could not start: ") + e.what();
    push_message_error_ = true;
  }
}

std::string GuiApp::push_open_source(const std::string& spec) {
  if (spec == "synthetic") {
    push_camera_.reset();
    push_source_ = spec;
    push_frame_serial_ = 0;  // the rig's frame again
    return "";
  }
  try {
    auto src = vision::open_frame_source(spec);
    core::Image first;
    if (!src->read(first) || first.empty()) return spec + ": no frame came";
    push_camera_ = std::move(src);
    push_source_ = spec;
    push_frame_ = std::move(first);
    views_->set_om_frame(push_frame_);
    push_picks_.clear(), push_pick_m_.clear(), push_plan_.reset(), push_plan_px_.clear(), push_pending_ = -1;
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

// [SECTION] Per frame: the worker's news ------------------------------------------------

void GuiApp::push_pull() {
  if (!push_) return;
  push_live_ = push_->live();
  // Only the UI starts jobs, after this: idle now means idle until then.
  if (!push_live_.busy && push_live_.calibrated) push_tip_px_ = push_->tip_pixel();
  if (push_source_ == "synthetic") {
    core::Image f;
    std::uint64_t serial = 0;
    if (push_->frame_if_new(push_frame_serial_, f, serial)) {
      push_frame_ = std::move(f);
      push_frame_serial_ = serial;
      views_->set_om_frame(push_frame_);
      if (push_live_.busy && push_live_.job == "push") ++push_om_frames_;
    }
  } else if (push_camera_ && now_s_ >= push_camera_next_s_) {
    push_camera_next_s_ = now_s_ + 1.0 / 15;
    core::Image f;
    if (push_camera_->read(f) && !f.empty()) {
      push_frame_ = std::move(f);
      views_->set_om_frame(push_frame_);
    }
  }
  // Legs done: the picks move to where the post-push image found them.
  for (; push_legs_seen_ < push_live_.legs.size(); ++push_legs_seen_) {
    const tasks::PushLegReport& r = push_live_.legs[push_legs_seen_];
    if (r.pick < 0 || std::size_t(r.pick) >= push_picks_.size()) continue;
    if (r.detected) {
      push_picks_[std::size_t(r.pick)].center_px = r.detected_px;
      if (std::size_t(r.pick) < push_pick_m_.size()) push_pick_m_[std::size_t(r.pick)] = r.detected_m;
    }
    if (r.leg == r.legs - 1 || r.failed) {
      push_picks_[std::size_t(r.pick)].target_px.reset();
      push_picks_[std::size_t(r.pick)].placed = !r.failed && r.detected;
    }
  }
  if (push_live_.busy && push_live_.job == "push") {
    push_fps_sum_ += fps_, ++push_fps_frames_;
    push_om_seconds_ += frame_ms_ * 1e-3;
  }
  // A job ended: say how, and plan what is left.
  if (push_was_busy_ && !push_live_.busy) {
    if (!push_live_.error.empty()) {
      push_message_ = push_live_.error;
      push_message_error_ = true;
    } else if (!push_live_.legs.empty() && push_ran_) {
      double worst = 0;
      int failed = 0;
      for (const auto& l : push_live_.legs) worst = std::max(worst, l.error_m), failed += l.failed ? 1 : 0;
      push_message_ = failed ? std::to_string(failed) + " push(es) failed: see the results"
                             : "Done: " + std::to_string(push_live_.legs.size()) + " push(es), largest error " + nm(worst) +
                                   " (post-push image). Click more particles, or Calibrate again.";
      push_message_error_ = failed > 0;
    } else if (push_live_.calibrated) {
      push_message_ = "Calibrated and parked. Click a particle on the OM panel.";
      push_message_error_ = false;
    }
    // Every particle on the new frozen image: the unpicked ones are drawn and avoided.
    push_seen_px_.clear();
    for (const vision::Detection& d : push_->detect_all(push_method_)) push_seen_px_.push_back(d.center_px);
    push_plan_.reset();
    push_plan_px_.clear();
    push_replan();
  }
  push_was_busy_ = push_live_.busy;
}

// [SECTION] Picking and planning ---------------------------------------------------------

void GuiApp::push_replan() {
  push_plan_.reset();
  push_plan_px_.clear();
  push_plan_why_.clear();
  if (!push_ || push_->busy()) return;
  // The picks in the sample frame, for the 3-D and 2-D views.
  push_pick_m_.clear();
  for (const auto& p : push_picks_) push_pick_m_.push_back(push_->sample_of_pixel(p.center_px).value_or(Vector2d::Zero()));
  // The particles seen but not picked (a pick is within 1.5 R_a of its detection).
  push_other_px_.clear(), push_other_m_.clear();
  const double r_px = push_->setup().params.particle.radius_m / push_->scale_m_per_px();
  for (const Vector2d& s : push_seen_px_) {
    bool picked = false;
    for (const auto& p : push_picks_) picked = picked || (p.center_px - s).norm() < 1.5 * r_px;
    if (picked) continue;
    push_other_px_.push_back(s);
    push_other_m_.push_back(push_->sample_of_pixel(s).value_or(Vector2d::Zero()));
  }
  const bool any_target = std::any_of(push_picks_.begin(), push_picks_.end(), [](const tasks::PushPick& p) { return p.target_px.has_value(); });
  if (!any_target) return;
  std::string why;
  push_plan_ = push_->plan(push_picks_, why, push_other_px_);
  push_plan_why_ = why;
  if (!push_plan_) return;
  int order = 1;
  for (const auto& m : push_plan_->plan.moves) {
    for (std::size_t li = 0; li < m.legs.size(); ++li) {
      const auto& l = m.legs[li];
      PlanLegPx q;
      q.from = push_->pixel_of_world(l.from_m);
      q.to = push_->pixel_of_world(l.to_m);
      q.landing = push_->pixel_of_world(l.landing_point_m);
      q.order = order, q.leg = int(li), q.legs = int(m.legs.size());
      q.approach_deg = l.approach_angle_rad * 180 / 3.14159265358979323846;
      q.length_m = l.length_m;
      push_plan_px_.push_back(q);
    }
    if (!m.legs.empty()) ++order;
  }
}

void GuiApp::push_click(const Vector2d& px) {
  push_last_click_px_ = px;
  if (push_source_ != "synthetic") {
    // A camera or a file: detection only (no rig behind the picture).
    vision::DetectOptions o;
    o.method = push_method_;
    push_last_detection_ = vision::detect_particle(push_frame_, px, o);
    push_message_ = push_last_detection_->found
                        ? "detected (detection only: pushing needs the virtual rig or AFM hardware)"
                        : "no particle here: " + push_last_detection_->why;
    push_message_error_ = !push_last_detection_->found;
    return;
  }
  if (!push_ || push_->busy()) {
    push_message_ = "the rig is busy: wait for it (or Abort)";
    push_message_error_ = true;
    return;
  }
  // The click after a particle's is its target.
  if (!push_line_targets_ && push_pending_ >= 0 && std::size_t(push_pending_) < push_picks_.size()) {
    push_picks_[std::size_t(push_pending_)].target_px = px;
    push_pending_ = -1;
    // A target on a particle not picked yet: the planner must know it is there.
    if (const auto d = push_->detect(px, push_method_); d && d->found) {
      const double r = push_->setup().params.particle.radius_m / push_->scale_m_per_px();
      bool known = false;
      for (const auto& p : push_picks_) known = known || (p.center_px - d->center_px).norm() < 1.5 * r;
      if (!known && (d->center_px - px).norm() < 2 * r) push_picks_.push_back({d->center_px, d->radius_px, std::nullopt});
    }
    push_replan();
    push_message_ = push_plan_ && push_plan_->plan.feasible ? "Plan ready: Run, or click another particle."
                                                            : "No feasible plan: " + push_plan_why_;
    push_message_error_ = !(push_plan_ && push_plan_->plan.feasible);
    return;
  }
  const std::optional<vision::Detection> d = push_->detect(px, push_method_);
  push_last_detection_ = d;
  if (!d || !d->found) {
    push_message_ = "no particle under the click" + (d ? ": " + d->why : std::string());
    push_message_error_ = true;
    return;
  }
  // A click on a particle already picked selects it again (a new target).
  const double r = push_->setup().params.particle.radius_m / push_->scale_m_per_px();
  int index = -1;
  for (std::size_t i = 0; i < push_picks_.size(); ++i)
    if ((push_picks_[i].center_px - d->center_px).norm() < 1.5 * r) index = int(i);
  if (index < 0) {
    push_picks_.push_back({d->center_px, d->radius_px, std::nullopt});
    index = int(push_picks_.size()) - 1;
  } else {
    push_picks_[std::size_t(index)].center_px = d->center_px;
  }
  push_pending_ = push_line_targets_ ? -1 : index;
  push_replan();
  push_message_ = push_line_targets_ ? "Particle " + std::to_string(index + 1) + " picked: pick more, then drag the target line."
                                     : "Particle " + std::to_string(index + 1) + " picked: now click its target.";
  push_message_error_ = false;
}

void GuiApp::push_views_input(const ViewInput2D& input) {
  if (input.om_click_px) push_click(*input.om_click_px);
  if (input.om_right_click_px && push_ && !push_->busy()) {
    // Right click: drop the nearest pick, or keep an unpicked particle as an obstacle.
    const Vector2d px = *input.om_right_click_px;
    int nearest = -1;
    double best = 1e300;
    for (std::size_t i = 0; i < push_picks_.size(); ++i)
      if ((push_picks_[i].center_px - px).norm() < best) best = (push_picks_[i].center_px - px).norm(), nearest = int(i);
    const double r = push_->setup().params.particle.radius_m / push_->scale_m_per_px();
    if (nearest >= 0 && best < 2 * r) {
      push_picks_.erase(push_picks_.begin() + nearest);
      push_pending_ = -1;
      push_message_ = "pick removed";
    } else if (auto d = push_->detect(px, push_method_); d && d->found) {
      push_picks_.push_back({d->center_px, d->radius_px, std::nullopt});
      push_message_ = "obstacle added: the planner keeps the pushes clear of it";
    }
    push_message_error_ = false;
    push_replan();
  }
  if (push_line_targets_ && input.om_drag_from_px && input.om_drag_px) push_line_px_ = {*input.om_drag_from_px, *input.om_drag_px};
  if (push_line_targets_ && input.om_drag_ended && push_line_px_ && push_ && !push_->busy()) {
    // Targets evenly along the line, one per pick (the planner assigns them).
    if (push_picks_.empty()) {
      push_message_ = "pick the particles first, then drag the line";
      push_message_error_ = true;
    } else {
      const auto t = tasks::targets_on_polyline({(*push_line_px_)[0], (*push_line_px_)[1]}, int(push_picks_.size()));
      for (std::size_t i = 0; i < push_picks_.size(); ++i) push_picks_[i].target_px = t[i];
      push_replan();
      push_message_ = push_plan_ && push_plan_->plan.feasible ? "Plan ready: Run." : "No feasible plan: " + push_plan_why_;
      push_message_error_ = !(push_plan_ && push_plan_->plan.feasible);
    }
  }
}

// [SECTION] Controls -------------------------------------------------------------------------

std::string GuiApp::push_status() const {
  if (!push_) return "rig: not running";
  char buf[64];
  if (push_live_.busy) std::snprintf(buf, sizeof buf, "rig %.1f× real time", push_live_.real_time_factor);
  else std::snprintf(buf, sizeof buf, "rig idle%s", push_live_.calibrated ? " (parked)" : "");
  return buf;
}

void GuiApp::push_calibration_table() {
  const json::Value& c = push_live_.calibration;
  auto num = [&](const char* part, const char* key) -> double {
    const json::Value* p = c.find(part);
    const json::Value* v = p ? p->find(key) : nullptr;
    return v && v->is_number() ? v->as_number() : NAN;
  };
  if (!push_live_.calibrated) {
    ImGui::TextDisabled("not calibrated yet");
    return;
  }
  if (ImGui::BeginTable("##cal", 2, ImGuiTableFlags_SizingStretchProp)) {
    auto row = [&](const char* name, const std::string& value) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextDisabled("%s", name);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(value.c_str());
    };
    char b[96];
    std::snprintf(b, sizeof b, "s %s/px, φ %.2f°, γ %.2f°", nm(num("frame", "scale_m_per_px")).c_str(),
                  num("frame", "phi_deg"), num("frame", "gamma_deg"));
    row("frame (7.14)", b);
    std::snprintf(b, sizeof b, "rms %s (%.2f px), max %s", nm(num("frame", "rms_residual_m")).c_str(),
                  num("frame", "rms_residual_px"), nm(num("frame", "max_residual_m")).c_str());
    row("residuals", b);
    std::snprintf(b, sizeof b, "φx %.3f°, φy %.3f°", num("tilt", "phi_x_deg"), num("tilt", "phi_y_deg"));
    row("tilt", b);
    std::snprintf(b, sizeof b, "line rms %s / %s", nm(num("tilt", "x_line_rms_residual_m")).c_str(),
                  nm(num("tilt", "y_line_rms_residual_m")).c_str());
    row("", b);
    const json::Value* tp = c.find("tip") ? c.find("tip")->find("tip_pixel") : nullptr;
    if (tp && tp->is_array() && tp->as_array().size() == 2) {
      std::snprintf(b, sizeof b, "(%.1f, %.1f) px", tp->as_array()[0].as_number(), tp->as_array()[1].as_number());
      row("tip (7.15)", b);
    }
    std::snprintf(b, sizeof b, "%s off the truth", nm(num("tip", "tip_position_error_m")).c_str());
    row("", b);
    std::snprintf(b, sizeof b, "%s above the substrate", nm(num("park", "tip_height_m")).c_str());
    row("T1 park", b);
    ImGui::EndTable();
  }
}

void GuiApp::push_controls() {
  ImGui::PushFont(window_.fonts().large);
  ImGui::TextUnformatted("Task-based pushing");
  ImGui::PopFont();
  ImGui::TextDisabled("Sec. 7.5.2: the OM panel is a touch panel");
  ImGui::Spacing();
  // The status line: what to do next, or what went wrong.
  ImGui::PushTextWrapPos(0);
  const ImVec4 colour = push_message_error_ ? ImVec4(1.f, 0.5f, 0.42f, 1.f) : ImVec4(0.55f, 0.85f, 0.9f, 1.f);
  if (push_live_.busy) ImGui::TextColored({0.98f, 0.78f, 0.35f, 1.f}, "%s", push_live_.activity.c_str());
  else ImGui::TextColored(colour, "%s", push_message_.c_str());
  ImGui::PopTextWrapPos();
  probe_.item("push_status");
  ImGui::Separator();

  // The picture: the rig's camera, a camera, a video file.
  const char* sources[] = {"virtual rig (synthetic)", "camera", "video file"};
  int source = push_source_ == "synthetic" ? 0 : push_source_.rfind("camera:", 0) == 0 ? 1 : 2;
  ImGui::TextDisabled("source");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##push_source", &source, sources, 3) && source == 0) push_open_source("synthetic");
  probe_.item("push_source");
  if (source == 1) {
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("index##cam", &push_camera_index_);
    push_camera_index_ = std::clamp(push_camera_index_, 0, 63);
    ImGui::SameLine();
    if (ImGui::Button("Open camera")) {
      const std::string why = push_open_source("camera:" + std::to_string(push_camera_index_));
      push_message_ = why.empty() ? "camera open: clicks detect particles (no rig to push with)" : why;
      push_message_error_ = !why.empty();
    }
  } else if (source == 2) {
    ImGui::SetNextItemWidth(-80);
    ImGui::InputText("##video", push_video_path_, sizeof push_video_path_);
    ImGui::SameLine();
    if (ImGui::Button("Open##video")) {
      const std::string why = push_open_source(std::string("file:") + push_video_path_);
      push_message_ = why.empty() ? "video open: clicks detect particles (no rig to push with)" : why;
      push_message_error_ = !why.empty();
    }
  }
  const bool rig = push_ && push_source_ == "synthetic";
  const bool busy = push_ && push_->busy();

  // Calibrate and park.
  if (!rig || busy) ImGui::BeginDisabled();
  if (ImGui::Button(push_live_.calibrated ? "Calibrate again + park (T1)" : "1. Calibrate + park (T1)", {-1, 0}) && push_) {
    push_picks_.clear(), push_pick_m_.clear(), push_plan_.reset(), push_plan_px_.clear(), push_pending_ = -1;
    push_ran_ = false;
    push_->calibrate();
    push_was_busy_ = true;
  }
  if (!rig || busy) ImGui::EndDisabled();
  probe_.item("push_calibrate");

  // How a click becomes a particle; how targets are given.
  const char* methods[] = {"threshold-centroid (thesis)", "connected components (OpenCV)", "ellipse fit (OpenCV)"};
  int method = int(push_method_);
  ImGui::TextDisabled("detector");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##push_method", &method, methods, 3)) push_method_ = vision::DetectMethod(method);
  probe_.item("push_method");
  ImGui::TextDisabled("targets");
  ImGui::SameLine(90);
  int targets = push_line_targets_ ? 1 : 0;
  if (ImGui::RadioButton("click per particle", &targets, 0)) push_line_targets_ = false, push_line_px_.reset();
  ImGui::SameLine();
  if (ImGui::RadioButton("line", &targets, 1)) push_line_targets_ = true, push_pending_ = -1;
  ImGui::TextDisabled("speed");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(-1);
  int speed = 3;
  for (int i = 0; i < 4; ++i)
    if (kSpeeds[i] == push_speed_) speed = i;
  if (ImGui::Combo("##push_speed", &speed, kSpeedLabels, 4)) {
    push_speed_ = kSpeeds[speed];
    if (push_) push_->set_speed(push_speed_);
  }

  // Run, abort, clear.
  const bool can_run = rig && !busy && push_live_.calibrated && push_plan_ && push_plan_->plan.feasible &&
                       !push_plan_->plan.moves.empty();
  if (!can_run) ImGui::BeginDisabled();
  if (ImGui::Button("2. Run the pushes (T3)", {-1, 34}) && push_plan_) {
    if (push_->run(*push_plan_, push_picks_, push_method_)) {
      push_ran_ = true, push_was_busy_ = true;
      push_legs_seen_ = 0;
      push_fps_sum_ = 0, push_fps_frames_ = 0, push_om_frames_ = 0, push_om_seconds_ = 0;
    }
  }
  if (!can_run) ImGui::EndDisabled();
  probe_.item("push_run");
  if (!can_run && rig && !busy) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("%s", !push_live_.calibrated ? "Run needs the calibration and T1 first."
                              : push_picks_.empty()  ? "Run needs a particle and its target."
                              : push_plan_why_.empty() ? "Run needs a target."
                                                       : ("No plan: " + push_plan_why_).c_str());
    ImGui::PopTextWrapPos();
  }
  if (!busy) ImGui::BeginDisabled();
  if (ImGui::Button("Abort", {100, 0}) && push_) push_->abort();
  if (!busy) ImGui::EndDisabled();
  ImGui::SameLine();
  if (busy) ImGui::BeginDisabled();
  if (ImGui::Button("Clear picks", {110, 0})) {
    push_picks_.clear(), push_pick_m_.clear(), push_pending_ = -1, push_line_px_.reset();
    push_replan();
  }
  ImGui::SameLine();
  if (ImGui::Button("New sample", {-1, 0})) {
    push_restart();
    views_->set_map(push_map_, push_frame_);
  }
  if (busy) ImGui::EndDisabled();
  if (push_ && push_->spent()) {
    ImGui::TextColored({1.f, 0.5f, 0.42f, 1.f}, "aborted: New sample restarts the rig");
  }

  // The calibrations.
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::TextDisabled("Calibrations");
  push_calibration_table();

  // The plan.
  ImGui::Separator();
  ImGui::TextDisabled("Plan");
  if (push_plan_ && push_plan_->plan.feasible) {
    ImGui::Text("%zu move(s), %s of pushing", push_plan_->plan.moves.size(), nm(push_plan_->plan.total_push_m).c_str());
    for (const PlanLegPx& q : push_plan_px_) {
      ImGui::Text("#%d%s  %s, from %.0f°%s", q.order, q.legs > 1 ? (q.leg == 0 ? "a" : "b") : "", nm(q.length_m).c_str(),
                  q.approach_deg, q.legs > 1 && q.leg == 0 ? "  (detour)" : "");
    }
  } else if (!push_plan_why_.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored({1.f, 0.5f, 0.42f, 1.f}, "%s", push_plan_why_.c_str());
    ImGui::PopTextWrapPos();
  } else {
    ImGui::TextDisabled("%zu pick(s), no target", push_picks_.size());
  }
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("Right click: drop a pick, or mark a particle as an obstacle. The planner may swap targets "
                      "to shorten the pushes.");
  ImGui::PopTextWrapPos();
}

// [SECTION] Plots and results -----------------------------------------------------------------

void GuiApp::push_plots(ImVec2 size) {
  plot_push_.series = {{"measured deflection", "deflection_V", colors::slave, push_live_.trace_t_s, push_live_.trace_measured_V},
                       {"predictive model", "model_deflection_V", colors::master, push_live_.trace_t_s,
                        push_live_.trace_model_V, true}};
  const float w = std::floor(size.x * 0.5f);
  plot_push_.draw("##push plot", {w, size.y});
  probe_.rect("plot_push", plot_push_.rect());
  handle_plot_exports(plot_push_);
  ImGui::SameLine();
  ImGui::BeginChild("##push results", {0, size.y}, true);
  ImGui::TextUnformatted("Each push: the model against the post-push image");
  if (ImGui::BeginTable("##legs", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"push", "particle", "model vs image", "error to goal", "truth (sim)", "time"})
      ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const auto& l : push_live_.legs) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::Text("#%d%s", l.move + 1, l.legs > 1 ? (l.leg == 0 ? "a" : "b") : "");
      ImGui::TableSetColumnIndex(1);
      ImGui::Text("%d", l.pick + 1);
      if (l.failed) {
        ImGui::TableSetColumnIndex(2);
        ImGui::TextColored({1.f, 0.5f, 0.42f, 1.f}, "failed: %s", l.why.c_str());
        continue;
      }
      ImGui::TableSetColumnIndex(2);
      if (l.detected) ImGui::Text("%.0f nm", l.predicted_vs_detected_m * 1e9);
      else ImGui::TextDisabled("not seen");
      ImGui::TableSetColumnIndex(3);
      if (l.detected) ImGui::Text("%.0f nm", l.error_m * 1e9);
      ImGui::TableSetColumnIndex(4);
      if (l.true_error_m >= 0) ImGui::TextDisabled("%.0f nm", l.true_error_m * 1e9);
      ImGui::TableSetColumnIndex(5);
      ImGui::TextDisabled("%.1f s", l.simulated_s);
    }
    ImGui::EndTable();
  }
  if (push_live_.legs.empty()) ImGui::TextDisabled("no push yet");
  ImGui::EndChild();
  probe_.item("push_results");
}

// [SECTION] The views: the OM overlay and the 3-D / 2-D scene ----------------------------------

core::Scene GuiApp::push_scene() const {
  core::Scene scene;
  if (!push_) return scene;
  auto z_of = [](const Vector2d&) { return 0.0; };  // the levelled substrate
  const double ra = push_->setup().params.particle.radius_m;
  // The particles the operator knows of: where the image saw them, the one
  // being pushed where the model says it is (the predictive display).
  for (std::size_t i = 0; i < push_pick_m_.size(); ++i) {
    Vector2d q = push_pick_m_[i];
    const bool moving = push_live_.busy && push_live_.pushing_pick == int(i) && push_live_.model_started;
    if (moving) q = push_live_.predicted_m;
    scene.particles.push_back({{q.x(), q.y(), z_of(q) + ra}, ra, int(i), moving, false});
  }
  // The others the image shows (not picked), in a neutral colour.
  for (std::size_t i = 0; i < push_other_m_.size(); ++i) {
    const Vector2d& q = push_other_m_[i];
    scene.particles.push_back({{q.x(), q.y(), z_of(q) + ra}, ra, int(push_pick_m_.size() + i), false, true});
  }
  core::TipState tip;
  tip.apex_m = {push_live_.tip_over_sample_m.x(), push_live_.tip_over_sample_m.y(),
                z_of(push_live_.tip_over_sample_m) + std::min(push_live_.tip_height_m, 4 * ra)};
  tip.radius_m = push_->setup().params.tip.radius_m;
  tip.in_contact = push_live_.tip_height_m < 5e-9;
  scene.tip = tip;
  return scene;
}

void GuiApp::push_overlay(ImDrawList* dl) {
  push_overlay_items_ = 0;
  if (push_frame_.empty()) return;
  const ImVec4 ri = views_->om_image_rect();
  const float sx = (ri.z - ri.x) / float(push_frame_.width), sy = (ri.w - ri.y) / float(push_frame_.height);
  dl->PushClipRect({ri.x, ri.y}, {ri.z, ri.w}, true);
  const bool calibrating = push_live_.busy && push_live_.job == "calibration";
  const bool rig = push_source_ == "synthetic" && push_;
  // Marks fixed to the sample move with it while the stage is away.
  const Vector2d shift = rig ? push_live_.shift_px : Vector2d::Zero();
  auto at = [&](const Vector2d& px, bool on_sample = true) {
    const Vector2d p = on_sample ? px + shift : px;
    return ImVec2{ri.x + float(p.x()) * sx, ri.y + float(p.y()) * sy};
  };
  auto text = [&](ImVec2 p, ImU32 col, const std::string& s) {
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddRectFilled({p.x - 2, p.y - 1}, {p.x + ts.x + 2, p.y + ts.y + 1}, IM_COL32(0, 0, 0, 150), 2);
    dl->AddText(p, col, s.c_str());
  };
  auto cross_x = [&](ImVec2 p, float r, ImU32 col, float t) {
    dl->AddLine({p.x - r, p.y - r}, {p.x + r, p.y + r}, col, t);
    dl->AddLine({p.x - r, p.y + r}, {p.x + r, p.y - r}, col, t);
    ++push_overlay_items_;
  };
  auto plus = [&](ImVec2 p, float r, ImU32 col, float t) {
    dl->AddLine({p.x - r, p.y}, {p.x + r, p.y}, col, t);
    dl->AddLine({p.x, p.y - r}, {p.x, p.y + r}, col, t);
    ++push_overlay_items_;
  };
  auto arrow = [&](ImVec2 a, ImVec2 b, ImU32 col, float t) {
    dl->AddLine(a, b, col, t);
    const float dx = b.x - a.x, dy = b.y - a.y, len = std::max(std::hypot(dx, dy), 1e-3f);
    const float ux = dx / len, uy = dy / len, h = std::min(9.f, 0.4f * len);
    dl->AddTriangleFilled(b, {b.x - h * ux + 0.5f * h * uy, b.y - h * uy - 0.5f * h * ux},
                          {b.x - h * ux - 0.5f * h * uy, b.y - h * uy + 0.5f * h * ux}, col);
    ++push_overlay_items_;
  };
  // The camera's nominal scale (the calibrated one is the worker's while it calibrates).
  const float r_px = push_ ? float(push_->setup().params.particle.radius_m / push_->setup().camera.frame.scale_m_per_px) : 10.f;
  const float r_screen = r_px * sx;

  if (rig) {
    // The tip (fixed in the camera).
    const Vector2d tip = push_live_.calibrated && !calibrating ? push_tip_px_ : push_->setup().camera.tip_pixel();
    plus(at(tip, false), 6, kTip, 1.5f);
    text({at(tip, false).x + 9, at(tip, false).y + 2}, kTip, push_live_.calibrated ? "tip M" : "tip (guess)");
  }
  if (!calibrating) {
    // The plan: leg arrows from the landing point (the approach side) through the particle to the goal.
    for (const PlanLegPx& q : push_plan_px_) {
      if (push_live_.busy) break;
      dl->AddLine(at(q.landing), at(q.from), IM_COL32(90, 255, 90, 120), 1.f);
      dl->AddCircle(at(q.landing), 3.f, kPlan, 12, 1.5f);
      arrow(at(q.from), at(q.to), kPlan, 2.f);
      if (q.leg == 0) text({at(q.landing).x - 26, at(q.landing).y + 4}, kPlan, "#" + std::to_string(q.order));
    }
    // The picks: detected centre and region; their targets.
    for (std::size_t i = 0; i < push_picks_.size(); ++i) {
      const tasks::PushPick& p = push_picks_[i];
      const bool moving = push_live_.busy && push_live_.pushing_pick == int(i);
      if (moving) continue;
      const ImU32 col = p.target_px || push_pending_ == int(i) ? kPick : IM_COL32(150, 160, 175, 255);
      dl->AddCircle(at(p.center_px), r_screen + 3, col, 32, 2.f);
      plus(at(p.center_px), 3, col, 1.f);
      text({at(p.center_px).x + r_screen + 4, at(p.center_px).y - r_screen - 8}, col,
           p.target_px || push_pending_ == int(i) ? std::to_string(i + 1)
           : p.placed                              ? std::to_string(i + 1) + " placed"
                                                   : std::to_string(i + 1) + " obstacle");
      if (p.target_px) {
        cross_x(at(*p.target_px), 6, kTarget, 2.5f);
        if (push_plan_px_.empty()) dl->AddLine(at(p.center_px), at(*p.target_px), IM_COL32(255, 70, 70, 110), 1.f);
      }
    }
    if (push_line_targets_ && push_line_px_) dl->AddLine(at((*push_line_px_)[0]), at((*push_line_px_)[1]), kTarget, 1.5f);
    // The run's pushes: goal, model, and where the post-push image found it.
    for (const tasks::PushLegReport& l : push_live_.legs) {
      cross_x(at(l.goal_px), 6, kTarget, 2.f);
      if (!l.detected) continue;
      dl->AddCircle(at(l.predicted_px), r_screen, kPredicted, 32, 1.5f);
      dl->AddCircle(at(l.detected_px), r_screen + 3, kDetected, 32, 2.f);
      ++push_overlay_items_;
      if (!push_live_.busy || &l == &push_live_.legs.back())
        text({at(l.detected_px).x + r_screen + 5, at(l.detected_px).y + 2}, kDetected,
             "error " + std::to_string(int(std::lround(l.error_m * 1e9))) + " nm");
    }
    // The live predictive display: the modelled particle where the camera
    // would see it now (it moves at the UI's rate; the frame behind it and
    // the H_xy cross and label are of the frame's instant).
    if (push_live_.busy && push_live_.model_started) {
      const Vector2d now_px = push_live_.predicted_now_px + push_live_.shift_now_px - shift;
      dl->AddCircleFilled(at(now_px), r_screen, IM_COL32(255, 140, 0, 90), 32);
      dl->AddCircle(at(now_px), r_screen, kPredicted, 32, 2.f);
      ++push_overlay_items_;
      if (push_live_.predicted) {
        plus(at(push_live_.hxy_px), 4, kHxy, 1.5f);
        text({at(now_px).x + r_screen + 4, at(now_px).y + 4}, kPredicted, "model: pushed " + nm(push_live_.predicted_pushed_m));
      }
    }
    // The last click's detection (camera or file sources, failed clicks).
    if (push_last_detection_ && push_last_click_px_ && (push_source_ != "synthetic" || !push_last_detection_->found)) {
      plus(at(*push_last_click_px_, false), 5, IM_COL32(200, 200, 200, 200), 1.f);
      if (push_last_detection_->found) {
        dl->AddCircle(at(push_last_detection_->center_px, false), float(push_last_detection_->radius_px) * sx, kPick, 32, 2.f);
        plus(at(push_last_detection_->center_px, false), 3, kPick, 1.f);
      }
    }
  }
  // The particle under the mouse would be picked here: nothing drawn (the click decides).
  dl->PopClipRect();
  // Truth rectangles for scripts (the simulation's particles on screen: `click @om_particle_0`).
  if (rig) {
    for (std::size_t i = 0; i < push_live_.truth.size(); ++i) {
      const Vector2d px = push_->setup().camera.pixel_of(push_live_.truth[i].center_m, push_live_.tip_over_sample_m);
      const ImVec2 c = at(px, false);
      const float half = float(push_live_.truth[i].radius_m / push_->setup().camera.frame.scale_m_per_px) * sx;
      probe_.rect("om_particle_" + std::to_string(i), {c.x - half, c.y - half, c.x + half, c.y + half});
    }
  }
}

// [SECTION] Script actions and readouts ----------------------------------------------------------

std::string GuiApp::push_action(const std::vector<std::string>& args) {
  if (mode_ != Mode::push) set_mode(Mode::push);
  if (args.empty()) return "push needs calibrate, run, abort, clear, restart, method M, targets pairs|line, speed X or source S";
  const std::string& a = args[0];
  if (!push_) return "the virtual rig is not running";
  if (a == "calibrate") {
    if (!push_->calibrate()) return "the rig is busy";
    push_picks_.clear(), push_pick_m_.clear(), push_plan_.reset(), push_plan_px_.clear(), push_pending_ = -1;
    push_seen_px_.clear(), push_other_px_.clear(), push_other_m_.clear();
    push_was_busy_ = true;
  } else if (a == "run") {
    if (!push_plan_ || !push_plan_->plan.feasible) return "no feasible plan to run" + (push_plan_why_.empty() ? "" : ": " + push_plan_why_);
    if (!push_->run(*push_plan_, push_picks_, push_method_)) return "the rig is busy or not calibrated";
    push_ran_ = push_was_busy_ = true;
    push_legs_seen_ = 0;
    push_fps_sum_ = 0, push_fps_frames_ = 0, push_om_frames_ = 0, push_om_seconds_ = 0;
  } else if (a == "abort") {
    push_->abort();
  } else if (a == "clear") {
    push_picks_.clear(), push_pick_m_.clear(), push_pending_ = -1;
    push_replan();
  } else if (a == "restart") {
    push_restart();
    views_->set_map(push_map_, push_frame_);
  } else if (a == "method") {
    auto m = args.size() > 1 ? vision::parse_detect_method(args[1]) : std::nullopt;
    if (!m) return "push method needs " + vision::detect_method_list();
    push_method_ = *m;
  } else if (a == "targets") {
    if (args.size() < 2 || (args[1] != "pairs" && args[1] != "line")) return "push targets needs pairs or line";
    push_line_targets_ = args[1] == "line";
    push_pending_ = -1;
  } else if (a == "speed") {
    char* end = nullptr;
    const double v = args.size() > 1 ? std::strtod(args[1].c_str(), &end) : -1;
    if (!end || *end || !(v >= 0) || v > 1000) return "push speed needs a factor in [0, 1000] (0: as fast as it runs)";
    push_speed_ = v;
    push_->set_speed(v);
  } else if (a == "source") {
    if (args.size() < 2) return "push source needs synthetic, camera:N or file:PATH";
    return push_open_source(args[1]);
  } else {
    return "unknown push action '" + a + "'";
  }
  return "";
}

void GuiApp::push_readouts() {
  probe_.value("push_busy", push_live_.busy);
  probe_.value("push_job", push_live_.job);
  probe_.value("push_activity", push_live_.activity);
  probe_.value("push_error", push_live_.error);
  probe_.value("push_message", push_message_);
  probe_.value("push_calibrated", push_live_.calibrated && !push_live_.busy);
  probe_.value("push_picks", static_cast<unsigned long long>(push_picks_.size()));
  probe_.value("push_seen", static_cast<unsigned long long>(push_seen_px_.size()));
  probe_.value("push_others", static_cast<unsigned long long>(push_other_px_.size()));
  probe_.value("push_plan_feasible", push_plan_ && push_plan_->plan.feasible);
  probe_.value("push_plan_moves", static_cast<unsigned long long>(push_plan_ ? push_plan_->plan.moves.size() : 0));
  probe_.value("push_overlay_items", push_overlay_items_);
  probe_.value("push_predicted", push_live_.busy && push_live_.model_started);
  probe_.value("push_om_frame_ms", 1e3 * push_live_.frame_cost_s);
  if (push_live_.busy && push_live_.model_started) {
    // The live model against the simulation's truth (the nearest particle).
    double best = 1e300;
    for (const auto& p : push_live_.truth) best = std::min(best, (p.center_m - push_live_.predicted_m).norm());
    probe_.value("push_live_model_vs_truth_m", best);
    probe_.value("push_live_model_from_tip_m", (push_live_.predicted_m - push_live_.tip_over_sample_m).norm());
  }
  probe_.value("push_real_time_factor", push_live_.real_time_factor);
  probe_.value("push_legs_done", static_cast<unsigned long long>(push_live_.legs.size()));
  const bool done = push_ran_ && !push_live_.busy && !push_live_.legs.empty();
  probe_.value("push_done", done);
  if (push_fps_frames_ > 0) probe_.value("push_fps_while_pushing", push_fps_sum_ / double(push_fps_frames_));
  if (push_om_seconds_ > 0) probe_.value("push_om_fps_while_pushing", double(push_om_frames_) / push_om_seconds_);
  if (!push_live_.legs.empty()) {
    const tasks::PushLegReport& l = push_live_.legs.back();
    probe_.value("push_last_failed", l.failed);
    probe_.value("push_last_detected", l.detected);
    probe_.value("push_last_error_m", l.error_m);
    probe_.value("push_last_true_error_m", l.true_error_m);
    probe_.value("push_last_model_vs_image_m", l.predicted_vs_detected_m);
    probe_.value("push_last_goal_px", json::Array{l.goal_px.x(), l.goal_px.y()});
    probe_.value("push_last_detected_px", json::Array{l.detected_px.x(), l.detected_px.y()});
  }
  if (push_live_.calibrated) probe_.value("push_calibration", push_live_.calibration);
  probe_.value("push_source", push_source_);
  if (push_live_.calibrated) probe_.value("push_tip_px", json::Array{push_tip_px_.x(), push_tip_px_.y()});
  if (push_last_detection_) {
    probe_.value("push_last_detection_found", push_last_detection_->found);
    probe_.value("push_last_detection_px",
                 json::Array{push_last_detection_->center_px.x(), push_last_detection_->center_px.y()});
  }
  if (!push_picks_.empty()) {
    json::Array picks;
    for (const auto& p : push_picks_) picks.push_back(json::Array{p.center_px.x(), p.center_px.y()});
    probe_.value("push_pick_px", picks);
  }
}

}  // namespace telenano::app::gui

#include "app/gui/mode_push.hpp"

#include <algorithm>
#include <cmath>

#include "app/gui/script_actions.hpp"
#include "app/gui/style.hpp"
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

PushMode::PushMode(ModeHost& host, SessionHost& session)
    : host_(host), session_(session), plot_("deflection during the push (Steps 8-10)", {"t", "s"}, {"ζ_z", "V"}) {
  plot_.export_dir = host.out_dir();
}

PushMode::~PushMode() = default;

void PushMode::enter() {
  session_.stop();  // the teleoperation loop has nothing to do here
  if (!rig_ || rig_->spent()) restart();
  ViewPanel& views = host_.views();
  if (rig_) views.set_map(map_, frame_);
  // Eq. 4.3 with z at the lateral scale (xy_range 3 over 30 um): the
  // particles are round, the tip's height above the substrate true.
  views.edit_3d().z_range = 0.2;
  views.set_om_large(true);
  views.edit_2d().color_bar = false;  // a levelled, flat substrate
}

void PushMode::leave() {
  if (rig_ && rig_->busy()) rig_->abort();
  ViewPanel& views = host_.views();
  views.edit_3d().z_range = render::View3DSettings{}.z_range;
  views.set_om_large(false);
  views.edit_2d().color_bar = render::View2DSettings{}.color_bar;
}

void PushMode::restart() {
  rig_.reset();
  clear_picks();
  seen_px_.clear(), other_px_.clear(), other_m_.clear();
  legs_seen_ = 0;
  ran_ = was_busy_ = false;
  last_detection_.reset();
  line_px_.reset();
  frame_serial_ = 0;
  stats_ = {};
  try {
    rig_ = std::make_unique<tasks::PushWorkbench>(tasks::pushing_mode_setup());
    rig_->set_speed(speed_);
    map_ = substrate_map(rig_->setup().sample);
    live_ = rig_->live();
    std::uint64_t serial = 0;
    if (rig_->frame_if_new(0, frame_, serial)) frame_serial_ = serial;
    message_ = "Calibrate the rig, then click a particle on the OM panel.";
    message_error_ = false;
  } catch (const std::exception& e) {
    rig_.reset();
    message_ = std::string("the virtual rig could not start: ") + e.what();
    message_error_ = true;
  }
}

std::string PushMode::open_source(const vision::FrameSourceSpec& spec) {
  if (spec.kind == vision::FrameSourceSpec::Kind::synthetic) {
    camera_.reset();
    source_ = spec;
    frame_serial_ = 0;  // the rig's frame again
    return "";
  }
  try {
    auto src = vision::open_frame_source(spec);
    core::Image first;
    if (!src->read(first) || first.empty()) return spec.to_string() + ": no frame came";
    camera_ = std::move(src);
    source_ = spec;
    frame_ = std::move(first);
    host_.views().set_om_frame(frame_);
    clear_picks();
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

// [SECTION] Per frame: the worker's news ------------------------------------------------

void PushMode::pull() {
  if (!rig_) return;
  live_ = rig_->live();
  // Only the UI starts jobs, after this: idle now means idle until then.
  if (!live_.busy && live_.calibrated) tip_px_ = rig_->tip_pixel();
  if (synthetic()) {
    core::Image f;
    std::uint64_t serial = 0;
    if (rig_->frame_if_new(frame_serial_, f, serial)) {
      frame_ = std::move(f);
      frame_serial_ = serial;
      host_.views().set_om_frame(frame_);
      if (live_.busy && live_.job == tasks::PushJob::push) ++stats_.om_frames;
    }
  } else if (camera_ && host_.clock().now_s >= camera_next_s_) {
    camera_next_s_ = host_.clock().now_s + 1.0 / 15;
    core::Image f;
    if (camera_->read(f) && !f.empty()) {
      frame_ = std::move(f);
      host_.views().set_om_frame(frame_);
    }
  }
  // Legs done: the picks move to where the post-push image found them.
  for (; legs_seen_ < live_.legs.size(); ++legs_seen_) {
    const tasks::PushLegReport& r = live_.legs[legs_seen_];
    if (r.pick < 0 || std::size_t(r.pick) >= picks_.size()) continue;
    if (r.detected) {
      picks_[std::size_t(r.pick)].center_px = r.detected_px;
      if (std::size_t(r.pick) < pick_m_.size()) pick_m_[std::size_t(r.pick)] = r.detected_m;
    }
    if (r.leg == r.legs - 1 || r.failed) {
      picks_[std::size_t(r.pick)].target_px.reset();
      picks_[std::size_t(r.pick)].placed = !r.failed && r.detected;
    }
  }
  if (live_.busy && live_.job == tasks::PushJob::push) {
    stats_.fps_sum += host_.clock().fps, ++stats_.fps_frames;
    stats_.om_seconds += host_.clock().frame_ms * 1e-3;
  }
  // A job ended: say how, and plan what is left.
  if (was_busy_ && !live_.busy) {
    if (!live_.error.empty()) {
      message_ = live_.error;
      message_error_ = true;
    } else if (!live_.legs.empty() && ran_) {
      double worst = 0;
      int failed = 0;
      for (const auto& l : live_.legs) worst = std::max(worst, l.error_m), failed += l.failed ? 1 : 0;
      message_ = failed ? std::to_string(failed) + " push(es) failed: see the results"
                             : "Done: " + std::to_string(live_.legs.size()) + " push(es), largest error " + nm(worst) +
                                   " (post-push image). Click more particles, or Calibrate again.";
      message_error_ = failed > 0;
    } else if (live_.calibrated) {
      message_ = "Calibrated and parked. Click a particle on the OM panel.";
      message_error_ = false;
    }
    // Every particle on the new frozen image: the unpicked ones are drawn and avoided.
    seen_px_.clear();
    for (const vision::Detection& d : rig_->detect_all(method_)) seen_px_.push_back(d.center_px);
    plan_.reset();
    plan_px_.clear();
    replan();
  }
  was_busy_ = live_.busy;
}

// [SECTION] Picking and planning ---------------------------------------------------------

void PushMode::replan() {
  plan_.reset();
  plan_px_.clear();
  plan_why_.clear();
  if (!rig_ || rig_->busy()) return;
  // The picks in the sample frame, for the 3-D and 2-D views.
  pick_m_.clear();
  for (const auto& p : picks_) pick_m_.push_back(rig_->sample_of_pixel(p.center_px).value_or(Vector2d::Zero()));
  // The particles seen but not picked (a pick is within 1.5 R_a of its detection).
  other_px_.clear(), other_m_.clear();
  const double r_px = rig_->setup().params.particle.radius_m / rig_->scale_m_per_px();
  for (const Vector2d& s : seen_px_) {
    bool picked = false;
    for (const auto& p : picks_) picked = picked || (p.center_px - s).norm() < 1.5 * r_px;
    if (picked) continue;
    other_px_.push_back(s);
    other_m_.push_back(rig_->sample_of_pixel(s).value_or(Vector2d::Zero()));
  }
  const bool any_target = std::any_of(picks_.begin(), picks_.end(), [](const tasks::PushPick& p) { return p.target_px.has_value(); });
  if (!any_target) return;
  std::string why;
  plan_ = rig_->plan(picks_, why, other_px_);
  plan_why_ = why;
  if (!plan_) return;
  int order = 1;
  for (const auto& m : plan_->plan.moves) {
    for (std::size_t li = 0; li < m.legs.size(); ++li) {
      const auto& l = m.legs[li];
      PlanLegPx q;
      q.from = rig_->pixel_of_world(l.from_m);
      q.to = rig_->pixel_of_world(l.to_m);
      q.landing = rig_->pixel_of_world(l.landing_point_m);
      q.order = order, q.leg = int(li), q.legs = int(m.legs.size());
      q.approach_deg = l.approach_angle_rad * 180 / 3.14159265358979323846;
      q.length_m = l.length_m;
      plan_px_.push_back(q);
    }
    if (!m.legs.empty()) ++order;
  }
}

void PushMode::click(const Vector2d& px) {
  last_click_px_ = px;
  if (!synthetic()) {
    // A camera or a file: detection only (no rig behind the picture).
    vision::DetectOptions o;
    o.method = method_;
    last_detection_ = vision::detect_particle(frame_, px, o);
    message_ = last_detection_->found
                        ? "detected (detection only: pushing needs the virtual rig or AFM hardware)"
                        : "no particle here: " + last_detection_->why;
    message_error_ = !last_detection_->found;
    return;
  }
  if (!rig_ || rig_->busy()) {
    message_ = "the rig is busy: wait for it (or Abort)";
    message_error_ = true;
    return;
  }
  // The click after a particle's is its target.
  if (!line_targets_ && pending_ >= 0 && std::size_t(pending_) < picks_.size()) {
    picks_[std::size_t(pending_)].target_px = px;
    pending_ = -1;
    // A target on a particle not picked yet: the planner must know it is there.
    if (const auto d = rig_->detect(px, method_); d && d->found) {
      const double r = rig_->setup().params.particle.radius_m / rig_->scale_m_per_px();
      bool known = false;
      for (const auto& p : picks_) known = known || (p.center_px - d->center_px).norm() < 1.5 * r;
      if (!known && (d->center_px - px).norm() < 2 * r) picks_.push_back({d->center_px, d->radius_px, std::nullopt});
    }
    replan();
    message_ = plan_ && plan_->plan.feasible ? "Plan ready: Run, or click another particle."
                                                            : "No feasible plan: " + plan_why_;
    message_error_ = !(plan_ && plan_->plan.feasible);
    return;
  }
  const std::optional<vision::Detection> d = rig_->detect(px, method_);
  last_detection_ = d;
  if (!d || !d->found) {
    message_ = "no particle under the click" + (d ? ": " + d->why : std::string());
    message_error_ = true;
    return;
  }
  // A click on a particle already picked selects it again (a new target).
  const double r = rig_->setup().params.particle.radius_m / rig_->scale_m_per_px();
  int index = -1;
  for (std::size_t i = 0; i < picks_.size(); ++i)
    if ((picks_[i].center_px - d->center_px).norm() < 1.5 * r) index = int(i);
  if (index < 0) {
    picks_.push_back({d->center_px, d->radius_px, std::nullopt});
    index = int(picks_.size()) - 1;
  } else {
    picks_[std::size_t(index)].center_px = d->center_px;
  }
  pending_ = line_targets_ ? -1 : index;
  replan();
  message_ = line_targets_ ? "Particle " + std::to_string(index + 1) + " picked: pick more, then drag the target line."
                                     : "Particle " + std::to_string(index + 1) + " picked: now click its target.";
  message_error_ = false;
}

void PushMode::views_input(const ViewInput2D& input) {
  if (input.om_click_px) click(*input.om_click_px);
  if (input.om_right_click_px && rig_ && !rig_->busy()) {
    // Right click: drop the nearest pick, or keep an unpicked particle as an obstacle.
    const Vector2d px = *input.om_right_click_px;
    int nearest = -1;
    double best = 1e300;
    for (std::size_t i = 0; i < picks_.size(); ++i)
      if ((picks_[i].center_px - px).norm() < best) best = (picks_[i].center_px - px).norm(), nearest = int(i);
    const double r = rig_->setup().params.particle.radius_m / rig_->scale_m_per_px();
    if (nearest >= 0 && best < 2 * r) {
      picks_.erase(picks_.begin() + nearest);
      pending_ = -1;
      message_ = "pick removed";
    } else if (auto d = rig_->detect(px, method_); d && d->found) {
      picks_.push_back({d->center_px, d->radius_px, std::nullopt});
      message_ = "obstacle added: the planner keeps the pushes clear of it";
    }
    message_error_ = false;
    replan();
  }
  if (line_targets_ && input.om_drag_from_px && input.om_drag_px) line_px_ = {*input.om_drag_from_px, *input.om_drag_px};
  if (line_targets_ && input.om_drag_ended && line_px_ && rig_ && !rig_->busy()) {
    // Targets evenly along the line, one per pick (the planner assigns them).
    if (picks_.empty()) {
      message_ = "pick the particles first, then drag the line";
      message_error_ = true;
    } else {
      const auto t = tasks::targets_on_polyline({(*line_px_)[0], (*line_px_)[1]}, int(picks_.size()));
      for (std::size_t i = 0; i < picks_.size(); ++i) picks_[i].target_px = t[i];
      replan();
      message_ = plan_ && plan_->plan.feasible ? "Plan ready: Run." : "No feasible plan: " + plan_why_;
      message_error_ = !(plan_ && plan_->plan.feasible);
    }
  }
}

// [SECTION] Controls -------------------------------------------------------------------------

std::optional<ModeStatus> PushMode::status() const {
  char rig[64], clock[48];
  if (!rig_) std::snprintf(rig, sizeof rig, "rig: not running");
  else if (live_.busy) std::snprintf(rig, sizeof rig, "rig %.1f× real time", live_.real_time_factor);
  else std::snprintf(rig, sizeof rig, "rig idle%s", live_.calibrated ? " (parked)" : "");
  std::snprintf(clock, sizeof clock, "rig t = %.2f s", live_.sim_time_s);
  return ModeStatus{rig, clock, 0};
}

ModeLayout PushMode::layout() const {
  // The OM panel is the touch panel, so the views take more room.
  return {"2-D  (particles: image and model)",
          line_targets_ ? "OM  click particles, drag the target line" : "OM  click a particle, then its target", 0.72f};
}

void PushMode::clear_picks() {
  picks_.clear(), pick_m_.clear(), plan_.reset(), plan_px_.clear(), pending_ = -1;
}

void PushMode::calibration_table() {
  const json::Value& c = live_.calibration;
  auto num = [&](const char* part, const char* key) -> double {
    const json::Value* p = c.find(part);
    const json::Value* v = p ? p->find(key) : nullptr;
    return v && v->is_number() ? v->as_number() : NAN;
  };
  if (!live_.calibrated) {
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

void PushMode::controls() {
  ImGui::PushFont(host_.fonts().large);
  ImGui::TextUnformatted("Task-based pushing");
  ImGui::PopFont();
  ImGui::TextDisabled("Sec. 7.5.2: the OM panel is a touch panel");
  ImGui::Spacing();
  // The status line: what to do next, or what went wrong.
  ImGui::PushTextWrapPos(0);
  const ImVec4 colour = message_error_ ? ImVec4(1.f, 0.5f, 0.42f, 1.f) : ImVec4(0.55f, 0.85f, 0.9f, 1.f);
  if (live_.busy) ImGui::TextColored({0.98f, 0.78f, 0.35f, 1.f}, "%s", live_.activity.c_str());
  else ImGui::TextColored(colour, "%s", message_.c_str());
  ImGui::PopTextWrapPos();
  host_.probe().item("push_status");
  ImGui::Separator();

  // The picture: the rig's camera, a camera, a video file.
  const char* sources[] = {"virtual rig (synthetic)", "camera", "video file"};
  int source = int(source_.kind);
  ImGui::TextDisabled("source");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##push_source", &source, sources, 3) && source == 0) open_source({});
  host_.probe().item("push_source");
  if (source == 1) {
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("index##cam", &camera_index_);
    camera_index_ = std::clamp(camera_index_, 0, 63);
    ImGui::SameLine();
    if (ImGui::Button("Open camera")) {
      const std::string why = open_source({vision::FrameSourceSpec::Kind::camera, camera_index_, ""});
      message_ = why.empty() ? "camera open: clicks detect particles (no rig to push with)" : why;
      message_error_ = !why.empty();
    }
  } else if (source == 2) {
    ImGui::SetNextItemWidth(-80);
    ImGui::InputText("##video", video_path_, sizeof video_path_);
    ImGui::SameLine();
    if (ImGui::Button("Open##video")) {
      const std::string why = open_source({vision::FrameSourceSpec::Kind::file, 0, video_path_});
      message_ = why.empty() ? "video open: clicks detect particles (no rig to push with)" : why;
      message_error_ = !why.empty();
    }
  }
  const bool rig = rig_ && synthetic();
  const bool busy = rig_ && rig_->busy();

  // Calibrate and park.
  if (!rig || busy) ImGui::BeginDisabled();
  if (ImGui::Button(live_.calibrated ? "Calibrate again + park (T1)" : "1. Calibrate + park (T1)", {-1, 0}) && rig_) {
    clear_picks();
    ran_ = false;
    rig_->calibrate();
    was_busy_ = true;
  }
  if (!rig || busy) ImGui::EndDisabled();
  host_.probe().item("push_calibrate");

  // How a click becomes a particle; how targets are given.
  const char* methods[] = {"threshold-centroid (thesis)", "connected components (OpenCV)", "ellipse fit (OpenCV)"};
  int method = int(method_);
  ImGui::TextDisabled("detector");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##push_method", &method, methods, 3)) method_ = vision::DetectMethod(method);
  host_.probe().item("push_method");
  ImGui::TextDisabled("targets");
  ImGui::SameLine(90);
  int targets = line_targets_ ? 1 : 0;
  if (ImGui::RadioButton("click per particle", &targets, 0)) line_targets_ = false, line_px_.reset();
  ImGui::SameLine();
  if (ImGui::RadioButton("line", &targets, 1)) line_targets_ = true, pending_ = -1;
  ImGui::TextDisabled("speed");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(-1);
  int speed = 3;
  for (int i = 0; i < 4; ++i)
    if (kSpeeds[i] == speed_) speed = i;
  if (ImGui::Combo("##push_speed", &speed, kSpeedLabels, 4)) {
    speed_ = kSpeeds[speed];
    if (rig_) rig_->set_speed(speed_);
  }

  // Run, abort, clear.
  const bool can_run = rig && !busy && live_.calibrated && plan_ && plan_->plan.feasible &&
                       !plan_->plan.moves.empty();
  if (!can_run) ImGui::BeginDisabled();
  if (ImGui::Button("2. Run the pushes (T3)", {-1, 34}) && plan_) {
    if (rig_->run(*plan_, picks_, method_)) {
      ran_ = true, was_busy_ = true;
      legs_seen_ = 0;
      stats_ = {};
    }
  }
  if (!can_run) ImGui::EndDisabled();
  host_.probe().item("push_run");
  if (!can_run && rig && !busy) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("%s", !live_.calibrated ? "Run needs the calibration and T1 first."
                              : picks_.empty()  ? "Run needs a particle and its target."
                              : plan_why_.empty() ? "Run needs a target."
                                                       : ("No plan: " + plan_why_).c_str());
    ImGui::PopTextWrapPos();
  }
  if (!busy) ImGui::BeginDisabled();
  if (ImGui::Button("Abort", {100, 0}) && rig_) rig_->abort();
  if (!busy) ImGui::EndDisabled();
  ImGui::SameLine();
  if (busy) ImGui::BeginDisabled();
  if (ImGui::Button("Clear picks", {110, 0})) {
    picks_.clear(), pick_m_.clear(), pending_ = -1, line_px_.reset();
    replan();
  }
  ImGui::SameLine();
  if (ImGui::Button("New sample", {-1, 0})) {
    restart();
    host_.views().set_map(map_, frame_);
  }
  if (busy) ImGui::EndDisabled();
  if (rig_ && rig_->spent()) {
    ImGui::TextColored({1.f, 0.5f, 0.42f, 1.f}, "aborted: New sample restarts the rig");
  }

  // The calibrations.
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::TextDisabled("Calibrations");
  calibration_table();

  // The plan.
  ImGui::Separator();
  ImGui::TextDisabled("Plan");
  if (plan_ && plan_->plan.feasible) {
    ImGui::Text("%zu move(s), %s of pushing", plan_->plan.moves.size(), nm(plan_->plan.total_push_m).c_str());
    for (const PlanLegPx& q : plan_px_) {
      ImGui::Text("#%d%s  %s, from %.0f°%s", q.order, q.legs > 1 ? (q.leg == 0 ? "a" : "b") : "", nm(q.length_m).c_str(),
                  q.approach_deg, q.legs > 1 && q.leg == 0 ? "  (detour)" : "");
    }
  } else if (!plan_why_.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored({1.f, 0.5f, 0.42f, 1.f}, "%s", plan_why_.c_str());
    ImGui::PopTextWrapPos();
  } else {
    ImGui::TextDisabled("%zu pick(s), no target", picks_.size());
  }
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("Right click: drop a pick, or mark a particle as an obstacle. The planner may swap targets "
                      "to shorten the pushes.");
  ImGui::PopTextWrapPos();
}

// [SECTION] Plots and results -----------------------------------------------------------------

void PushMode::plots(ImVec2 size) {
  plot_.series = {{"measured deflection", "deflection_V", colors::slave, live_.trace_t_s, live_.trace_measured_V},
                       {"predictive model", "model_deflection_V", colors::master, live_.trace_t_s,
                        live_.trace_model_V, true}};
  const float w = std::floor(size.x * 0.5f);
  plot_.draw("##push plot", {w, size.y});
  host_.probe().rect("plot_push", plot_.rect());
  host_.export_plot(plot_);
  ImGui::SameLine();
  ImGui::BeginChild("##push results", {0, size.y}, true);
  ImGui::TextUnformatted("Each push: the model against the post-push image");
  if (ImGui::BeginTable("##legs", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"push", "particle", "model vs image", "error to goal", "truth (sim)", "time"})
      ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const auto& l : live_.legs) {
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
  if (live_.legs.empty()) ImGui::TextDisabled("no push yet");
  ImGui::EndChild();
  host_.probe().item("push_results");
}

// [SECTION] The views: the OM overlay and the 3-D / 2-D scene ----------------------------------

core::Scene PushMode::scene() const {
  core::Scene scene;
  if (!rig_) return scene;
  auto z_of = [](const Vector2d&) { return 0.0; };  // the levelled substrate
  const double ra = rig_->setup().params.particle.radius_m;
  // The particles the operator knows of: where the image saw them, the one
  // being pushed where the model says it is (the predictive display).
  for (std::size_t i = 0; i < pick_m_.size(); ++i) {
    Vector2d q = pick_m_[i];
    const bool moving = live_.busy && live_.pushing_pick == int(i) && live_.model_started;
    if (moving) q = live_.predicted_m;
    scene.particles.push_back({{q.x(), q.y(), z_of(q) + ra}, ra, int(i), moving, false});
  }
  // The others the image shows (not picked), in a neutral colour.
  for (std::size_t i = 0; i < other_m_.size(); ++i) {
    const Vector2d& q = other_m_[i];
    scene.particles.push_back({{q.x(), q.y(), z_of(q) + ra}, ra, int(pick_m_.size() + i), false, true});
  }
  core::TipState tip;
  tip.apex_m = {live_.tip_over_sample_m.x(), live_.tip_over_sample_m.y(),
                z_of(live_.tip_over_sample_m) + std::min(live_.tip_height_m, 4 * ra)};
  tip.radius_m = rig_->setup().params.tip.radius_m;
  tip.in_contact = live_.tip_height_m < 5e-9;
  scene.tip = tip;
  return scene;
}

void PushMode::overlay(ImDrawList* dl) {
  overlay_items_ = 0;
  if (frame_.empty()) return;
  const ImVec4 ri = host_.views().om_image_rect();
  const float sx = (ri.z - ri.x) / float(frame_.width), sy = (ri.w - ri.y) / float(frame_.height);
  dl->PushClipRect({ri.x, ri.y}, {ri.z, ri.w}, true);
  const bool calibrating = live_.busy && live_.job == tasks::PushJob::calibration;
  const bool rig = synthetic() && rig_;
  // Marks fixed to the sample move with it while the stage is away.
  const Vector2d shift = rig ? live_.shift_px : Vector2d::Zero();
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
    ++overlay_items_;
  };
  auto plus = [&](ImVec2 p, float r, ImU32 col, float t) {
    dl->AddLine({p.x - r, p.y}, {p.x + r, p.y}, col, t);
    dl->AddLine({p.x, p.y - r}, {p.x, p.y + r}, col, t);
    ++overlay_items_;
  };
  auto arrow = [&](ImVec2 a, ImVec2 b, ImU32 col, float t) {
    dl->AddLine(a, b, col, t);
    const float dx = b.x - a.x, dy = b.y - a.y, len = std::max(std::hypot(dx, dy), 1e-3f);
    const float ux = dx / len, uy = dy / len, h = std::min(9.f, 0.4f * len);
    dl->AddTriangleFilled(b, {b.x - h * ux + 0.5f * h * uy, b.y - h * uy - 0.5f * h * ux},
                          {b.x - h * ux - 0.5f * h * uy, b.y - h * uy + 0.5f * h * ux}, col);
    ++overlay_items_;
  };
  // The camera's nominal scale (the calibrated one is the worker's while it calibrates).
  const float r_px = rig_ ? float(rig_->setup().params.particle.radius_m / rig_->setup().camera.frame.scale_m_per_px) : 10.f;
  const float r_screen = r_px * sx;

  if (rig) {
    // The tip (fixed in the camera).
    const Vector2d tip = live_.calibrated && !calibrating ? tip_px_ : rig_->setup().camera.tip_pixel();
    plus(at(tip, false), 6, kTip, 1.5f);
    text({at(tip, false).x + 9, at(tip, false).y + 2}, kTip, live_.calibrated ? "tip M" : "tip (guess)");
  }
  if (!calibrating) {
    // The plan: leg arrows from the landing point (the approach side) through the particle to the goal.
    for (const PlanLegPx& q : plan_px_) {
      if (live_.busy) break;
      dl->AddLine(at(q.landing), at(q.from), IM_COL32(90, 255, 90, 120), 1.f);
      dl->AddCircle(at(q.landing), 3.f, kPlan, 12, 1.5f);
      arrow(at(q.from), at(q.to), kPlan, 2.f);
      if (q.leg == 0) text({at(q.landing).x - 26, at(q.landing).y + 4}, kPlan, "#" + std::to_string(q.order));
    }
    // The picks: detected centre and region; their targets.
    for (std::size_t i = 0; i < picks_.size(); ++i) {
      const tasks::PushPick& p = picks_[i];
      const bool moving = live_.busy && live_.pushing_pick == int(i);
      if (moving) continue;
      const ImU32 col = p.target_px || pending_ == int(i) ? kPick : IM_COL32(150, 160, 175, 255);
      dl->AddCircle(at(p.center_px), r_screen + 3, col, 32, 2.f);
      plus(at(p.center_px), 3, col, 1.f);
      text({at(p.center_px).x + r_screen + 4, at(p.center_px).y - r_screen - 8}, col,
           p.target_px || pending_ == int(i) ? std::to_string(i + 1)
           : p.placed                              ? std::to_string(i + 1) + " placed"
                                                   : std::to_string(i + 1) + " obstacle");
      if (p.target_px) {
        cross_x(at(*p.target_px), 6, kTarget, 2.5f);
        if (plan_px_.empty()) dl->AddLine(at(p.center_px), at(*p.target_px), IM_COL32(255, 70, 70, 110), 1.f);
      }
    }
    if (line_targets_ && line_px_) dl->AddLine(at((*line_px_)[0]), at((*line_px_)[1]), kTarget, 1.5f);
    // The run's pushes: goal, model, and where the post-push image found it.
    for (const tasks::PushLegReport& l : live_.legs) {
      cross_x(at(l.goal_px), 6, kTarget, 2.f);
      if (!l.detected) continue;
      dl->AddCircle(at(l.predicted_px), r_screen, kPredicted, 32, 1.5f);
      dl->AddCircle(at(l.detected_px), r_screen + 3, kDetected, 32, 2.f);
      ++overlay_items_;
      if (!live_.busy || &l == &live_.legs.back())
        text({at(l.detected_px).x + r_screen + 5, at(l.detected_px).y + 2}, kDetected,
             "error " + std::to_string(int(std::lround(l.error_m * 1e9))) + " nm");
    }
    // The live predictive display: the modelled particle where the camera
    // would see it now (it moves at the UI's rate; the frame behind it and
    // the H_xy cross and label are of the frame's instant).
    if (live_.busy && live_.model_started) {
      const Vector2d now_px = live_.predicted_now_px + live_.shift_now_px - shift;
      dl->AddCircleFilled(at(now_px), r_screen, IM_COL32(255, 140, 0, 90), 32);
      dl->AddCircle(at(now_px), r_screen, kPredicted, 32, 2.f);
      ++overlay_items_;
      if (live_.predicted) {
        plus(at(live_.hxy_px), 4, kHxy, 1.5f);
        text({at(now_px).x + r_screen + 4, at(now_px).y + 4}, kPredicted, "model: pushed " + nm(live_.predicted_pushed_m));
      }
    }
    // The last click's detection (camera or file sources, failed clicks).
    if (last_detection_ && last_click_px_ && (!synthetic() || !last_detection_->found)) {
      plus(at(*last_click_px_, false), 5, IM_COL32(200, 200, 200, 200), 1.f);
      if (last_detection_->found) {
        dl->AddCircle(at(last_detection_->center_px, false), float(last_detection_->radius_px) * sx, kPick, 32, 2.f);
        plus(at(last_detection_->center_px, false), 3, kPick, 1.f);
      }
    }
  }
  // The particle under the mouse would be picked here: nothing drawn (the click decides).
  dl->PopClipRect();
  // Truth rectangles for scripts (the simulation's particles on screen: `click @om_particle_0`).
  if (rig) {
    for (std::size_t i = 0; i < live_.truth.size(); ++i) {
      const Vector2d px = rig_->setup().camera.pixel_of(live_.truth[i].center_m, live_.tip_over_sample_m);
      const ImVec2 c = at(px, false);
      const float half = float(live_.truth[i].radius_m / rig_->setup().camera.frame.scale_m_per_px) * sx;
      host_.probe().rect("om_particle_" + std::to_string(i), {c.x - half, c.y - half, c.x + half, c.y + half});
    }
  }
}

// [SECTION] Script actions and readouts ----------------------------------------------------------

std::optional<std::string> PushMode::action(const std::string& name, const std::vector<std::string>& args) {
  if (name != "push") return std::nullopt;
  if (host_.active_mode() != ModeKind::push) host_.switch_mode(ModeKind::push);
  const std::string& a = args[0];
  if (!rig_) return "the virtual rig is not running";
  if (a == "calibrate") {
    if (!rig_->calibrate()) return "the rig is busy";
    clear_picks();
    seen_px_.clear(), other_px_.clear(), other_m_.clear();
    was_busy_ = true;
  } else if (a == "run") {
    if (!plan_ || !plan_->plan.feasible) return "no feasible plan to run" + (plan_why_.empty() ? "" : ": " + plan_why_);
    if (!rig_->run(*plan_, picks_, method_)) return "the rig is busy or not calibrated";
    ran_ = was_busy_ = true;
    legs_seen_ = 0;
    stats_ = {};
  } else if (a == "abort") {
    rig_->abort();
  } else if (a == "clear") {
    picks_.clear(), pick_m_.clear(), pending_ = -1;
    replan();
  } else if (a == "restart") {
    restart();
    host_.views().set_map(map_, frame_);
  } else if (a == "method") {
    method_ = *vision::parse_detect_method(args[1]);
  } else if (a == "targets") {
    line_targets_ = args[1] == "line";
    pending_ = -1;
  } else if (a == "speed") {
    speed_ = action_number(args, 1);
    rig_->set_speed(speed_);
  } else if (a == "source") {
    return open_source(vision::FrameSourceSpec::parse(args[1]));
  }
  return "";
}

void PushMode::readouts(UiProbe& probe) const {
  probe.value("push_busy", live_.busy);
  probe.value("push_job", tasks::push_job_name(live_.job));
  probe.value("push_activity", live_.activity);
  probe.value("push_error", live_.error);
  probe.value("push_message", message_);
  probe.value("push_calibrated", live_.calibrated && !live_.busy);
  probe.value("push_picks", static_cast<unsigned long long>(picks_.size()));
  probe.value("push_seen", static_cast<unsigned long long>(seen_px_.size()));
  probe.value("push_others", static_cast<unsigned long long>(other_px_.size()));
  probe.value("push_plan_feasible", plan_ && plan_->plan.feasible);
  probe.value("push_plan_moves", static_cast<unsigned long long>(plan_ ? plan_->plan.moves.size() : 0));
  probe.value("push_overlay_items", overlay_items_);
  probe.value("push_predicted", live_.busy && live_.model_started);
  probe.value("push_om_frame_ms", 1e3 * live_.frame_cost_s);
  if (live_.busy && live_.model_started) {
    // The live model against the simulation's truth (the nearest particle).
    double best = 1e300;
    for (const auto& p : live_.truth) best = std::min(best, (p.center_m - live_.predicted_m).norm());
    probe.value("push_live_model_vs_truth_m", best);
    probe.value("push_live_model_from_tip_m", (live_.predicted_m - live_.tip_over_sample_m).norm());
  }
  probe.value("push_real_time_factor", live_.real_time_factor);
  probe.value("push_legs_done", static_cast<unsigned long long>(live_.legs.size()));
  const bool done = ran_ && !live_.busy && !live_.legs.empty();
  probe.value("push_done", done);
  if (stats_.fps_frames > 0) probe.value("push_fps_while_pushing", stats_.fps_sum / double(stats_.fps_frames));
  if (stats_.om_seconds > 0) probe.value("push_om_fps_while_pushing", double(stats_.om_frames) / stats_.om_seconds);
  if (!live_.legs.empty()) {
    const tasks::PushLegReport& l = live_.legs.back();
    probe.value("push_last_failed", l.failed);
    probe.value("push_last_detected", l.detected);
    probe.value("push_last_error_m", l.error_m);
    probe.value("push_last_true_error_m", l.true_error_m);
    probe.value("push_last_model_vs_image_m", l.predicted_vs_detected_m);
    probe.value("push_last_goal_px", json::Array{l.goal_px.x(), l.goal_px.y()});
    probe.value("push_last_detected_px", json::Array{l.detected_px.x(), l.detected_px.y()});
  }
  if (live_.calibrated) probe.value("push_calibration", live_.calibration);
  probe.value("push_source", source_.to_string());
  if (live_.calibrated) probe.value("push_tip_px", json::Array{tip_px_.x(), tip_px_.y()});
  if (last_detection_) {
    probe.value("push_last_detection_found", last_detection_->found);
    probe.value("push_last_detection_px",
                 json::Array{last_detection_->center_px.x(), last_detection_->center_px.y()});
  }
  if (!picks_.empty()) {
    json::Array picks;
    for (const auto& p : picks_) picks.push_back(json::Array{p.center_px.x(), p.center_px.y()});
    probe.value("push_pick_px", picks);
  }
}

}  // namespace telenano::app::gui

#include "app/gui/mode_push3d.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>

#include "app/edge/assets.hpp"
#include "app/edge/mesh_loader.hpp"
#include "app/gui/mode_panel.hpp"
#include "app/gui/script_actions.hpp"
#include "app/gui/style.hpp"
#include "app/vision/om_synthetic.hpp"
#include "physics/core/error.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};
// The map the views show: the substrate around the tip's start and the
// particle's path (the slave's frame: the tip starts at 0, 0).
constexpr double kMapOrigin_m = -1.5e-6, kMapSize_m = 5e-6;
// The cursor's travel: inside the arms' 20 mm (Sec. 5.1.1).
constexpr double kCursorMax_m = 0.0095;
// Arrow keys and Page Up / Down move the cursor this fast [m/s].
constexpr double kKeyRate_m_per_s = 2e-3;
// The signal plot keeps this many frames.
constexpr std::size_t kPlotRows = 2400;

}  // namespace

Push3dMode::Push3dMode(ModeHost& host, SessionHost& session)
    : host_(host),
      session_(session),
      setup_(haptics::push3d_setup()),
      plot_("felt forces α_f·F_s (solid) and hand forces F_m (dashed), means of " +
                std::to_string(int(std::lround(kPlotChunk_s * 1e3))) + " ms",
            {"t", "s"}, {"F", "N"}) {
  plot_.export_dir = host.out_dir();
  map_ = core::HeightMap(64, 64, kMapSize_m, kMapSize_m);
  map_.xoff_m = map_.yoff_m = kMapOrigin_m;
  map_.title = "substrate (3-DOF push)";
}

// The loop thread first: it pushes into records_ and reads the hands.
Push3dMode::~Push3dMode() { live_.reset(); }

void Push3dMode::enter() {
  session_.stop();  // the 3-DOF session is its own loop, stepped here
  if (!live_) error_ = restart();
  show_views();
}

void Push3dMode::show_views() {
  ViewPanel& views = host_.views();
  views.set_map(map_, core::Image{});
  // Eq. 4.3 with z near the lateral scale: the particle round, the tip's height true.
  views.edit_3d().z_range = 1.2;
  views.edit_2d().color_bar = false;
  // The tip and its cantilever as meshes (assets/meshes/), at their true size.
  if (!views.has_tip_meshes()) {
    try {
      const edge::TipMeshes meshes = edge::load_tip_meshes();
      views.set_tip_meshes(meshes.tip, meshes.cantilever);
    } catch (const std::exception& e) {
      host_.toast(std::string("no tip meshes (the tip is drawn as a ball): ") + e.what(), true);
    }
  }
  if (views.has_tip_meshes()) views.edit_3d().tip_model = render::TipModel::mesh;
}

void Push3dMode::leave() {
  stop_recording();
  live_.reset();  // the loop thread ends with the mode
  ViewPanel& views = host_.views();
  views.edit_3d().z_range = render::View3DSettings{}.z_range;
  views.edit_3d().tip_model = render::View3DSettings{}.tip_model;
  views.edit_2d().color_bar = render::View2DSettings{}.color_bar;
}

void Push3dMode::clear_signals() {
  t_s_.clear();
  for (auto& v : felt_N_) v.clear();
  for (auto& v : hand_N_) v.clear();
  felt_mean_N_ = hand_mean_N_ = {};
  pushes_ = 0;
  last_particle_contact_ = false;
  tick_samples_.clear();
  loop_rate_measured_hz_ = 0;
  snap_ = {};
}

std::string Push3dMode::restart() {
  stop_recording();  // a recording is of one session
  live_.reset();
  clear_signals();
  cursor_m_ = {};
  try {
    setup_ = haptics::push3d_setup();
    const physics::Params params =
        physics::load_params(edge::preset_path(setup_.preset), physics::parse_overrides(setup_.preset_overrides));
    haptics::bind_params(setup_, params, 1);
    for (auto& h : hands_)
      h = std::make_unique<haptics::SpringOperator>(kHandStiffness_N_per_m, kHandDamping_N_s_per_m, kHandMax_N);
    haptics::LoopConfig loop;
    loop.request_fifo = session_.options().realtime_priority;
    loop.watchdog_periods = session_.options().watchdog_periods;
    live_ = std::make_unique<haptics::Push3dSession>(
        setup_, controller_, std::array<haptics::Operator*, 3>{hands_[0].get(), hands_[1].get(), hands_[2].get()}, loop);
    live_->teleoperator().set_spring_operators({hands_[0].get(), hands_[1].get(), hands_[2].get()});
    if (!records_) records_ = std::make_unique<haptics::Teleop3dRecordQueue>();
    for (haptics::Teleop3dRecord r; records_->pop(r);) {
    }
    live_->teleoperator().set_record_queue(records_.get());
    // Where the slave starts (read before the loop thread owns it).
    const haptics::Push3dTruth& truth = live_->slave().truth();
    latest_ = haptics::Teleop3dRecord{};
    latest_.tip_x_m = truth.tip_m.x(), latest_.tip_y_m = truth.tip_m.y(), latest_.tip_height_m = truth.tip_height_m;
    latest_.particle_x_m = truth.particle_m.x(), latest_.particle_y_m = truth.particle_m.y();
    particle_start_m_ = {latest_.particle_x_m, latest_.particle_y_m};
    alpha_f_ = setup_.alpha_f;
    particle_radius_m_ = live_->slave().model().particle_radius_m;
    tip_radius_m_ = live_->slave().model().tip_radius_m;
    live_->start();
    return "";
  } catch (const std::exception& e) {
    live_.reset();
    return std::string("the 3-DOF session could not start: ") + e.what();
  }
}

double Push3dMode::pushed_m() const {
  return std::hypot(latest_.particle_x_m - particle_start_m_.x(), latest_.particle_y_m - particle_start_m_.y());
}

void Push3dMode::set_cursor(std::size_t axis, double cursor_m) {
  const double c = std::clamp(cursor_m, -kCursorMax_m, kCursorMax_m);
  if (c != cursor_m_[axis]) cursor_changed_s_ = latest_.t_s;
  cursor_m_[axis] = c;
  if (live_)
    live_->teleoperator().commands().push(
        {haptics::Teleop3dCommand::Kind::SetCursor, std::uint8_t(axis), cursor_m_[axis]});
}

double Push3dMode::cursor_for_tip(std::size_t axis, double tip_m) const {
  const haptics::LinearScaling& s = setup_.alpha_p[axis] > 0 ? haptics::LinearScaling{setup_.alpha_p[axis], 1}
                                                             : haptics::LinearScaling{};
  const double master_per_slave = controller_ == haptics::ControllerKind::VirtualImpedance
                                      ? haptics::vi_steady_position_ratio(s)
                                      : haptics::frs_steady_position_ratio(setup_.frs, s);
  return tip_m * master_per_slave;
}

// [SECTION] Per frame: keys, then a frame's worth of ticks --------------------------------

void Push3dMode::pull() {
  if (!live_ && !replaying_) return;
  const double dt = std::min(host_.clock().frame_ms * 1e-3, 0.1);  // a long frame moves a key's cursor no further
  if (!replaying_ && !ImGui::GetIO().WantTextInput) {
    const double step = kKeyRate_m_per_s * dt;
    if (ImGui::IsKeyDown(GLFW_KEY_RIGHT)) set_cursor(0, cursor_m_[0] + step);
    if (ImGui::IsKeyDown(GLFW_KEY_LEFT)) set_cursor(0, cursor_m_[0] - step);
    if (ImGui::IsKeyDown(GLFW_KEY_UP)) set_cursor(1, cursor_m_[1] + step);
    if (ImGui::IsKeyDown(GLFW_KEY_DOWN)) set_cursor(1, cursor_m_[1] - step);
    if (ImGui::IsKeyDown(GLFW_KEY_PAGE_DOWN)) set_cursor(2, cursor_m_[2] + step);  // toward the sample
    if (ImGui::IsKeyDown(GLFW_KEY_PAGE_UP)) set_cursor(2, cursor_m_[2] - step);
  }
  // The OM panel: the synthetic microscope over the tip, a few times a second.
  // The particle lies under the beam's pointed end (5 um beyond the tip, as
  // on the rig), so the image cannot show it: overlay() marks it.
  if (host_.clock().now_s >= om_next_s_) {
    om_next_s_ = host_.clock().now_s + 0.25;
    vision::OmOptions& om = om_;
    om.width = 320, om.height = 240, om.supersampling = 1;  // Table 3.1's 95 nm/px: 30 x 23 um
    om.center_m = Eigen::Vector2d(0.8e-6, 0.8e-6);
    om.tip_m = Eigen::Vector2d(latest_.tip_x_m, latest_.tip_y_m);
    om.cantilever_angle_deg = 180;  // the beam toward -y (cantilever_angle_deg 0 of the slave)
    host_.views().set_om_frame(vision::synthesize_om_image(map_, scene().particles, om));
  }
  if (replaying_) return;  // ReplayMode feeds the ticks
  // The ticks the loop thread ran since the last frame, and its newest snapshot.
  frame_rows_.clear();
  for (haptics::Teleop3dRecord r; records_->pop(r);) frame_rows_.push_back(r);
  absorb(frame_rows_);
  live_->teleoperator().snapshots().read(snap_);
  update_loop_rate();
}

void Push3dMode::update_loop_rate() {
  if (snap_.seq == 0) return;
  tick_samples_.emplace_back(host_.clock().now_s, snap_.loop.ticks);
  while (tick_samples_.size() > 2 && tick_samples_.back().first - tick_samples_.front().first > 2.0) tick_samples_.pop_front();
  const double dt = tick_samples_.back().first - tick_samples_.front().first;
  if (dt > 0.2) loop_rate_measured_hz_ = double(tick_samples_.back().second - tick_samples_.front().second) / dt;
}

void Push3dMode::absorb(const std::vector<haptics::Teleop3dRecord>& rows) {
  if (rows.empty()) return;
  if (writer_) {
    try {
      for (const haptics::Teleop3dRecord& r : rows) haptics::add_push3d_tick(*writer_, r, writer_meta_);
      writer_->flush();
    } catch (const FileError& e) {
      host_.toast(std::string("recording stopped: ") + e.what(), true);
      writer_.reset();  // disk full or gone: stop recording rather than the session
    }
  }
  latest_ = rows.back();
  for (const haptics::Teleop3dRecord& r : rows) {
    if (r.particle_contact && !last_particle_contact_) ++pushes_;
    last_particle_contact_ = r.particle_contact;
  }
  // The frame's means (shown), and the plot's rows: the means of every
  // kPlotChunk_s of ticks, whatever the frame rate.
  std::array<double, 3> felt{}, hand{}, chunk_felt{}, chunk_hand{};
  std::size_t chunk = 0;
  double chunk_start_s = rows.front().t_s;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const haptics::Teleop3dRecord& r = rows[i];
    for (std::size_t k = 0; k < 3; ++k) {
      const double f = alpha_f_[k] * r.slave_F_N[k];
      felt[k] += f, hand[k] += r.master_F_N[k];
      chunk_felt[k] += f, chunk_hand[k] += r.master_F_N[k];
    }
    ++chunk;
    if (i + 1 == rows.size() || rows[i + 1].t_s - chunk_start_s >= kPlotChunk_s) {
      t_s_.push_back(r.t_s);
      for (std::size_t k = 0; k < 3; ++k) {
        felt_N_[k].push_back(chunk_felt[k] / double(chunk));
        hand_N_[k].push_back(chunk_hand[k] / double(chunk));
      }
      chunk_felt = chunk_hand = {};
      chunk = 0;
      if (i + 1 < rows.size()) chunk_start_s = rows[i + 1].t_s;
    }
  }
  for (std::size_t k = 0; k < 3; ++k)
    felt_mean_N_[k] = felt[k] / double(rows.size()), hand_mean_N_[k] = hand[k] / double(rows.size());
  if (t_s_.size() > kPlotRows) {
    const auto cut = std::ptrdiff_t(kPlotRows / 4);
    t_s_.erase(t_s_.begin(), t_s_.begin() + cut);
    for (auto* v : {&felt_N_[0], &felt_N_[1], &felt_N_[2], &hand_N_[0], &hand_N_[1], &hand_N_[2]})
      v->erase(v->begin(), v->begin() + cut);
  }
}

// [SECTION] The panel -------------------------------------------------------------------

void Push3dMode::controls() {
  mode_heading(host_.fonts(), "3-DOF tele-push", "Ch. 8: a 3-DOF master, bending + torsion",
               "Drag on the 2-D view (or the arrow keys) to move the tip in x, y; Page Down / Up presses it down "
               "or lifts it. Push the particle and feel the normal and lateral forces.");
  ImGui::Spacing();
  UiProbe& probe = host_.probe();
  if (!error_.empty()) ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colors::fault), "%s", error_.c_str());
  // A replay: the recorded session's controls, shown but off.
  if (replaying_) {
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colors::master), "replay: the controls are off (%s)",
                       writer_meta_.controller.empty() ? "recorded" : writer_meta_.controller.c_str());
    probe.item("push3d_replay_note");
    ImGui::BeginDisabled();
  }
  int c = controller_ == haptics::ControllerKind::VirtualImpedance ? 0 : 1;
  ImGui::TextDisabled("controller");
  ImGui::SameLine(110);
  const bool changed = ImGui::RadioButton("VI", &c, 0);
  ImGui::SameLine();
  const bool changed2 = ImGui::RadioButton("FRS", &c, 1);
  if (changed || changed2) {
    controller_ = c == 0 ? haptics::ControllerKind::VirtualImpedance : haptics::ControllerKind::ForceReflectingServo;
    error_ = restart();
  }
  ImGui::SameLine();
  if (ImGui::Button("Restart", {-1, 0})) error_ = restart();
  probe.item("push3d_restart");

  // The press: the z cursor (toward the sample).
  double z = cursor_m_[2] * 1e3;
  const double lo = -kCursorMax_m * 1e3, hi = kCursorMax_m * 1e3;
  ImGui::TextDisabled("press (z)");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderScalar("##press", ImGuiDataType_Double, &z, &lo, &hi, "%.2f mm")) set_cursor(2, z * 1e-3);
  probe.item("push3d_press");

  // Per axis: hand, felt, master, slave.
  if (ImGui::BeginTable("##axes", 5, ImGuiTableFlags_SizingStretchSame)) {
    for (const char* h : {"axis", "hand F_m", "felt α_f·F_s", "x_m", "x_s"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (std::size_t k = 0; k < 3; ++k) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(kAxis[k]);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f N", hand_mean_N_[k]);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f N", felt_mean_N_[k]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(core::format_si(latest_.master_x_m[k], "m", 3).c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(core::format_si(latest_.slave_x_m[k], "m", 3).c_str());
    }
    ImGui::EndTable();
  }
  force_display();
  ImGui::TextDisabled("particle pushed %s", core::format_si(pushed_m(), "m", 3).c_str());
  ImGui::TextDisabled("tip %s, %s", latest_.substrate_contact ? "on the substrate" : "above it",
                      latest_.particle_contact ? "pushing" : "particle free");
  ImGui::TextDisabled("tip height %s", core::format_si(latest_.tip_height_m, "m", 3).c_str());
  ImGui::TextDisabled("torsional signal %.1f mV, normal %.2f V", 1e3 * latest_.lateral_V, latest_.normal_V);
  if (replaying_) ImGui::EndDisabled();
}

// The felt forces: the lateral one as an arrow in the sample plane, the
// normal one as a bar (1 N a division).
void Push3dMode::force_display() {
  const float size = 170;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##forces", {size + 60, size});
  host_.probe().rect("push3d_forces", {p0.x, p0.y, p0.x + size + 60, p0.y + size});
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 grid = IM_COL32(70, 76, 88, 255);
  dl->AddRect(p0, {p0.x + size, p0.y + size}, grid);
  const ImVec2 c{p0.x + size / 2, p0.y + size / 2};
  const float per_N = size / 2 / 1.5f;  // the square spans +-1.5 N
  for (int i = -1; i <= 1; ++i) {
    dl->AddLine({c.x + i * per_N, p0.y}, {c.x + i * per_N, p0.y + size}, grid);
    dl->AddLine({p0.x, c.y + i * per_N}, {p0.x + size, c.y + i * per_N}, grid);
  }
  auto arrow = [&](double fx, double fy, ImU32 col) {
    const ImVec2 e{c.x + float(std::clamp(fx, -1.5, 1.5)) * per_N, c.y - float(std::clamp(fy, -1.5, 1.5)) * per_N};
    dl->AddLine(c, e, col, 3);
    const float dx = e.x - c.x, dy = e.y - c.y, n = std::sqrt(dx * dx + dy * dy);
    if (n > 6) {
      const float ux = dx / n, uy = dy / n;
      dl->AddTriangleFilled(e, {e.x - 9 * ux + 5 * uy, e.y - 9 * uy - 5 * ux}, {e.x - 9 * ux - 5 * uy, e.y - 9 * uy + 5 * ux},
                            col);
    }
  };
  // The felt force is the slave's reaction on the hand: opposite to F_s.
  arrow(-felt_mean_N_[0], -felt_mean_N_[1], colors::slave);
  arrow(hand_mean_N_[0], hand_mean_N_[1], colors::master);
  dl->AddText({p0.x + 4, p0.y + 2}, colors::panel_label, "lateral (torsion)");
  // The normal force bar: 0 at the top, 2 N at the bottom.
  const float bx = p0.x + size + 20, bw = 24;
  dl->AddRect({bx, p0.y}, {bx + bw, p0.y + size}, grid);
  const double felt_z = felt_mean_N_[2];
  const float h = float(std::clamp(felt_z / 2.0, -0.1, 1.0)) * size;
  if (h > 0) dl->AddRectFilled({bx + 2, p0.y + 1}, {bx + bw - 2, p0.y + h}, colors::slave);
  const float hm = float(std::clamp(hand_mean_N_[2] / 2.0, 0.0, 1.0)) * size;
  dl->AddLine({bx - 4, p0.y + hm}, {bx + bw + 4, p0.y + hm}, colors::master, 2);
  dl->AddText({bx - 2, p0.y + size - 16}, colors::panel_label, "z");
}

// [SECTION] The views ---------------------------------------------------------------------

core::Scene Push3dMode::scene() const {
  core::Scene scene;
  if (!live_ && !replaying_) return scene;
  const double ra = particle_radius_m_;
  scene.particles.push_back({{latest_.particle_x_m, latest_.particle_y_m, ra}, ra, 0, latest_.particle_contact, false});
  core::TipState tip;
  tip.apex_m = {latest_.tip_x_m, latest_.tip_y_m, std::max(0.0, latest_.tip_height_m)};
  tip.radius_m = tip_radius_m_;
  tip.in_contact = latest_.substrate_contact || latest_.particle_contact;
  scene.tip = tip;
  return scene;
}

// Over the OM frame: the particle's outline and the tip where the model
// has them (the predictive display's marks, as the pushing mode draws them;
// the image itself shows the beam over both).
void Push3dMode::overlay(ImDrawList* dl) {
  const ViewPanel& views = host_.views();
  if ((!live_ && !replaying_) || views.om_width() != om_.width || views.om_height() != om_.height) return;
  const ImVec4 ri = views.om_image_rect();
  const float sx = (ri.z - ri.x) / float(om_.width), sy = (ri.w - ri.y) / float(om_.height);
  auto at = [&](double x_m, double y_m) {
    const Eigen::Vector2d px = vision::om_pixel_of(map_, om_, {x_m, y_m});
    return ImVec2{ri.x + float(px.x()) * sx, ri.y + float(px.y()) * sy};
  };
  dl->PushClipRect({ri.x, ri.y}, {ri.z, ri.w}, true);
  const ImVec2 p = at(latest_.particle_x_m, latest_.particle_y_m);
  const float r = std::max(4.f, float(particle_radius_m_ / om_.m_per_px) * sx);
  const ImU32 col = latest_.particle_contact ? colors::slave : IM_COL32(230, 200, 60, 255);
  dl->AddCircle(p, r, col, 32, 2.f);
  const ImVec2 t = at(latest_.tip_x_m, latest_.tip_y_m);
  dl->AddLine({t.x - 6, t.y}, {t.x + 6, t.y}, colors::master, 1.5f);
  dl->AddLine({t.x, t.y - 6}, {t.x, t.y + 6}, colors::master, 1.5f);
  // The label beside the mark, kept inside the frame.
  const char* label = "particle (under the beam)";
  const ImVec2 ts = ImGui::CalcTextSize(label);
  const ImVec2 lp{std::clamp(p.x - ts.x / 2, ri.x + 2, std::max(ri.x + 2, ri.z - ts.x - 2)), p.y + r + 4};
  dl->AddRectFilled({lp.x - 2, lp.y - 1}, {lp.x + ts.x + 2, lp.y + ts.y + 1}, IM_COL32(0, 0, 0, 150), 2);
  dl->AddText(lp, col, label);
  dl->PopClipRect();
  host_.probe().rect("push3d_om_particle", {p.x - r - 2, p.y - r - 2, p.x + r + 2, p.y + r + 2});
}

void Push3dMode::views_input(const ViewInput2D& input) {
  // A drag on the 2-D view: the tip's target in the plane (not in a replay).
  if (replaying_) return;
  if (input.drag_started) dragging_ = true;
  if (dragging_ && input.drag_m) {
    set_cursor(0, cursor_for_tip(0, input.drag_m->x()));
    set_cursor(1, cursor_for_tip(1, input.drag_m->y()));
  }
  if (input.drag_ended) dragging_ = false;
}

void Push3dMode::plots(ImVec2 size) {
  plot_.series.clear();
  const ImU32 axis_colors[3] = {colors::slave, colors::surface, colors::extra};
  for (std::size_t k = 0; k < 3; ++k) {
    plot_.series.push_back({std::string("α_f·F_s,") + kAxis[k], std::string("alpha_f_F_s_") + kAxis[k] + "_N", axis_colors[k],
                            t_s_, felt_N_[k]});
    plot_.series.push_back({std::string("F_m,") + kAxis[k], std::string("F_m_") + kAxis[k] + "_N", axis_colors[k], t_s_,
                            hand_N_[k], true});
  }
  plot_.draw("##push3d forces", size);
  host_.probe().rect("plot_push3d", plot_.rect());
  host_.export_plot(plot_);
}

std::optional<ModeStatus> Push3dMode::status() const {
  if (!live_ || replaying_) return std::nullopt;
  ModeStatus s;
  char loop[160];
  std::snprintf(loop, sizeof loop, "3-DOF %s loop thread %d Hz (measured %.0f), %llu misses",
                haptics::controller_name(controller_), int(live_->rate_hz()), loop_rate_measured_hz_,
                static_cast<unsigned long long>(snap_.loop.deadline_misses));
  s.loop = loop;
  char clock[48];
  std::snprintf(clock, sizeof clock, "t = %.2f s", latest_.t_s);
  s.clock = clock;
  return s;
}

std::optional<std::string> Push3dMode::action(const std::string& name, const std::vector<std::string>& args) {
  if (name != "push3d") return std::nullopt;
  if (host_.active_mode() != ModeKind::push3d) host_.switch_mode(ModeKind::push3d);
  const std::string& sub = args[0];
  if (sub == "restart") return error_ = restart();
  if (sub == "controller") {
    controller_ = args[1] == "vi" ? haptics::ControllerKind::VirtualImpedance : haptics::ControllerKind::ForceReflectingServo;
    return error_ = restart();
  }
  if (!live_) return error_.empty() ? std::string("no 3-DOF session") : error_;
  if (replaying_) return std::string("a replay takes no cursor (Back to live first)");
  if (sub == "cursor") {
    for (std::size_t k = 0; k < 3; ++k) set_cursor(k, action_number(args, k + 1));
  } else if (sub == "target") {
    set_cursor(0, cursor_for_tip(0, kMapOrigin_m + action_number(args, 1) * kMapSize_m));
    set_cursor(1, cursor_for_tip(1, kMapOrigin_m + action_number(args, 2) * kMapSize_m));
  } else if (sub == "z") {
    set_cursor(2, action_number(args, 1));
  }
  return "";
}

void Push3dMode::readouts(UiProbe& probe) const {
  probe.value("push3d_running", live_ != nullptr);
  probe.value("push3d_replaying", replaying_);
  if (!live_ && !replaying_) return;
  if (replaying_) {
    probe.value("push3d_replayed_ticks", double(replay_next_));
    probe.value("push3d_replay_done", replay_next_ >= replay_rows_.size());
  }
  probe.value("push3d_recording", writer_ != nullptr);
  probe.value("push3d_t_s", latest_.t_s);
  probe.value("push3d_tip_x_m", latest_.tip_x_m);
  probe.value("push3d_tip_y_m", latest_.tip_y_m);
  probe.value("push3d_particle_x_m", latest_.particle_x_m);
  probe.value("push3d_particle_y_m", latest_.particle_y_m);
  probe.value("push3d_controller", haptics::controller_name(controller_));
  probe.value("push3d_contact", latest_.substrate_contact);
  probe.value("push3d_particle_contact", latest_.particle_contact);
  probe.value("push3d_pushes", double(pushes_));
  probe.value("push3d_pushed_m", pushed_m());
  probe.value("push3d_tip_height_m", latest_.tip_height_m);
  // kSettle_s of the session's own time since a cursor last moved (scripts
  // wait on it: a slow frame slows the session, not the wall clock).
  probe.value("push3d_settled", latest_.t_s - cursor_changed_s_ >= kSettle_s);
  probe.value("push3d_faults", double(latest_.fault));
  if (live_) {  // the loop thread's figures (its snapshot)
    probe.value("push3d_loop_ticks", static_cast<unsigned long long>(snap_.loop.ticks));
    probe.value("push3d_loop_time_s", snap_.record.t_s);
    probe.value("push3d_loop_measured_rate_hz", loop_rate_measured_hz_);
    probe.value("push3d_deadline_misses", static_cast<unsigned long long>(snap_.loop.deadline_misses));
    probe.value("push3d_latched_faults", double(snap_.latched_faults));
    probe.value("push3d_scheduling", live_->loop().scheduling());
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string a = kAxis[k];
    probe.value("push3d_hand_" + a + "_N", hand_mean_N_[k]);  // the last frame's means
    probe.value("push3d_felt_" + a + "_N", felt_mean_N_[k]);
    probe.value("push3d_F_s_" + a + "_N", latest_.slave_F_N[k]);
    probe.value("push3d_F_m_" + a + "_N", latest_.master_F_N[k]);  // the last tick's
    probe.value("push3d_x_m_" + a + "_m", latest_.master_x_m[k]);
    probe.value("push3d_cursor_" + a + "_m", cursor_m_[k]);
  }
}

// [SECTION] Recording and replay ---------------------------------------------------------

std::optional<std::string> Push3dMode::start_recording(const std::string& path) {
  if (replaying_) return std::string("a replay is not recorded");
  if (!live_) return error_.empty() ? std::string("no 3-DOF session to record") : error_;
  stop_recording();
  writer_meta_ = haptics::Push3dRecordingMeta{};
  writer_meta_.preset = setup_.preset;
  writer_meta_.controller = haptics::controller_name(controller_);
  writer_meta_.end = "app";
  writer_meta_.alpha_p = setup_.alpha_p, writer_meta_.alpha_f = setup_.alpha_f;
  writer_meta_.particle_radius_m = particle_radius_m_, writer_meta_.tip_radius_m = tip_radius_m_;
  try {
    json::Value header = haptics::push3d_recording_header(writer_meta_);
    header["rate_hz"] = live_->rate_hz();
    writer_ = std::make_unique<haptics::RecordingWriter>(path, header);
  } catch (const FileError& e) {
    return std::string(e.what());
  }
  writer_t0_s_ = latest_.t_s;
  return std::string();
}

void Push3dMode::stop_recording() {
  if (!writer_) return;
  const std::string path = writer_->path();
  const auto n = writer_->samples();
  try {
    writer_->close();
    host_.toast("recorded " + std::to_string(n) + " ticks to " + path + " (telenano replay " + path + ")");
  } catch (const FileError& e) {
    host_.toast(e.what(), true);
  }
  writer_.reset();
}

std::optional<std::pair<std::string, double>> Push3dMode::recording() const {
  if (!writer_) return std::nullopt;
  return std::pair{writer_->path(), latest_.t_s - writer_t0_s_};
}

std::string Push3dMode::begin_replay(const haptics::Recording& rec) {
  if (!haptics::is_push3d_recording(rec)) return "not a 3-DOF push recording (mode push-3d)";
  stop_recording();
  live_.reset();  // Back to live starts a fresh session (enter())
  replay_rows_ = haptics::push3d_records(rec);
  writer_meta_ = haptics::push3d_recording_meta(rec);
  alpha_f_ = writer_meta_.alpha_f;
  particle_radius_m_ = writer_meta_.particle_radius_m;
  tip_radius_m_ = writer_meta_.tip_radius_m;
  replaying_ = true;
  replay_restart();
  return "";
}

void Push3dMode::replay_restart() {
  clear_signals();
  replay_next_ = 0;
  if (!replay_rows_.empty()) {
    latest_ = replay_rows_.front();
    particle_start_m_ = {latest_.particle_x_m, latest_.particle_y_m};
  }
}

void Push3dMode::replay_until(double t_s) {
  frame_rows_.clear();
  for (; replay_next_ < replay_rows_.size() && replay_rows_[replay_next_].t_s <= t_s; ++replay_next_)
    frame_rows_.push_back(replay_rows_[replay_next_]);
  absorb(frame_rows_);
}

void Push3dMode::end_replay() {
  if (!replaying_) return;
  replaying_ = false;
  replay_rows_.clear();
  writer_meta_ = haptics::Push3dRecordingMeta{};
  clear_signals();
}

}  // namespace telenano::app::gui

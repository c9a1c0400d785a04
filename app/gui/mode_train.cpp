#include "app/gui/mode_train.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include "app/gui/mode_panel.hpp"
#include "app/gui/script_actions.hpp"
#include "app/gui/style.hpp"
#include "app/training/scoring.hpp"
#include "haptics/devices/linear_motor.hpp"

namespace telenano::app::gui {

namespace {

constexpr std::size_t kSignalRows = 20000;  // plotted samples kept (one a frame: minutes)

ImVec4 color4(ImU32 c) { return ImGui::ColorConvertU32ToFloat4(c); }

// "62.5 nm", or "-" when the attempt has no such metric.
std::string metric_text(const std::string& key, double v) {
  if (!std::isfinite(v)) return "-";
  for (const char* unit : {"_N", "_m", "_s"}) {
    const std::string u(unit);
    if (key.size() > u.size() && key.compare(key.size() - u.size(), u.size(), u) == 0)
      return si_text(v, u.substr(1), 2);
  }
  return json::format_number(std::round(v * 1000) / 1000);
}

}  // namespace

TrainMode::TrainMode(ModeHost& host, SessionHost& session)
    : host_(host),
      session_(session),
      plot_force_("tip force during the attempt", {"t", "s"}, {"F_s", "N"}),
      plot_gap_("tip above the surface", {"t", "s"}, {"h", "m"}),
      plot_curve_("learning curve", {"attempt", "1"}, {"score", "1"}) {
  for (Plot* p : {&plot_force_, &plot_gap_, &plot_curve_}) p->export_dir = host.out_dir();
  try {
    course_ = &training::default_course();
  } catch (const std::exception& e) {
    course_error_ = e.what();
  }
}

TrainMode::~TrainMode() = default;

const training::Exercise& TrainMode::exercise() const { return course_->exercises[exercise_]; }

const training::ExerciseProgress* TrainMode::progress() const {
  return exercise_ < progress_.size() ? &progress_[exercise_] : nullptr;
}

void TrainMode::enter() {
  session_.stop();  // the teleoperation loop has nothing to do here: the attempt is the loop
  if (course_ && !db_) {
    if (db_path_.empty()) db_path_ = training::TrainingDb::default_path();
    db_error_ = open_record();
    choose(exercise_, 0);
  }
}

void TrainMode::leave() {
  if (run_) finish();  // an attempt left half-done counts as it stands
  session_.master_widget().release();
}

std::string TrainMode::open_record() {
  db_.reset();
  rows_.clear();
  progress_.clear();
  try {
    db_ = std::make_unique<training::TrainingDb>(db_path_);
    rows_ = db_->attempts(trainee_);
    progress_ = training::course_progress(*course_, rows_);
  } catch (const std::exception& e) {
    db_.reset();
    return e.what();  // the record is refused (damaged, foreign): attempts still run, unrecorded
  }
  return "";
}

void TrainMode::choose(std::size_t exercise, int level) {
  exercise_ = std::min(exercise, course_->exercises.size() - 1);
  const training::ExerciseProgress* p = progress();
  const int open = p ? p->level_reached : 1;
  level_ = level > 0 ? std::min(level, open) : open;
  level_ = std::clamp(level_, 1, int(this->exercise().levels.size()));
}

std::string TrainMode::start() {
  if (!course_) return course_error_;
  if (run_) return "an attempt is running (stop it first)";
  training::AttemptOptions o;
  o.level = level_;
  o.operator_spec = "gui:virtual-master";
  o.seed = std::uint64_t(rows_.size() + 1);
  const training::ExerciseProgress* p = progress();
  o.guidance = guidance_ == Guidance::on ? 1.0
               : guidance_ == Guidance::off ? 0.0
               : p ? training::attempt_guidance(*p, level_) : 1.0;
  session_.master_widget().release();
  hand_.F_N = 0;
  try {
    run_ = std::make_unique<training::AttemptRun>(*course_, exercise(), o, hand_);
  } catch (const std::exception& e) {
    return e.what();
  }
  run_guidance_ = o.guidance;
  result_.reset();
  for (auto* v : {&t_s_, &slave_F_N_, &gap_m_, &hand_F_N_}) v->clear();
  return "";
}

void TrainMode::finish() {
  if (!run_) return;
  run_->set_answer(answer_);
  result_ = run_->finish();
  run_.reset();
  result_exercise_ = exercise().id;
  result_id_ = 0;
  session_.master_widget().release();
  if (!db_) return;
  try {
    const json::Value doc = training::attempt_to_json(exercise(), *result_, trainee_);
    result_id_ = db_->record(trainee_, *result_, doc.find("metrics")->dump());
    rows_ = db_->attempts(trainee_);
    progress_ = training::course_progress(*course_, rows_);
  } catch (const std::exception& e) {
    db_error_ = e.what();
    host_.toast(db_error_, true);
  }
}

void TrainMode::pull() {
  if (!run_) return;
  // A frame's worth of the attempt, in real time, with the finger's force.
  hand_.F_N = session_.master_widget().finger_force_N();
  const double dt = std::min(host_.clock().frame_ms * 1e-3, kMaxFrameStep_s);
  const double target_s = run_->time_s() + dt;
  while (run_->time_s() < target_s && run_->step()) {
  }
  const training::AttemptSample& s = run_->latest();
  t_s_.push_back(s.t_s), slave_F_N_.push_back(s.slave_F_N), gap_m_.push_back(s.gap_m), hand_F_N_.push_back(s.hand_F_N);
  if (t_s_.size() > kSignalRows)
    for (auto* v : {&t_s_, &slave_F_N_, &gap_m_, &hand_F_N_}) v->erase(v->begin(), v->begin() + kSignalRows / 4);
  if (run_->over()) finish();
}

void TrainMode::controls() {
  mode_heading(host_.fonts(), "Training", "The course: exercises, scores, your record (docs/training.md)",
               "Pick an exercise, read it, Start, and do it with the master (drag down, wheel, Up/Down).");
  if (!course_) {
    ImGui::TextColored(color4(colors::fault), "The course could not be read: %s", course_error_.c_str());
    return;
  }
  UiProbe& probe = host_.probe();
  const bool running = run_ != nullptr;
  if (running) ImGui::BeginDisabled();
  // The trainee and the record.
  ImGui::SetNextItemWidth(160);
  if (ImGui::InputText("trainee", trainee_, sizeof trainee_, ImGuiInputTextFlags_EnterReturnsTrue)) {
    db_error_ = open_record();
    choose(exercise_, 0);
  }
  probe.item("train_trainee");
  if (!db_error_.empty()) ImGui::TextColored(color4(colors::fault), "not recorded: %s", db_error_.c_str());
  else ImGui::TextDisabled("%zu attempts in %s", rows_.size(), db_path_.c_str());
  // The exercise and its level.
  ImGui::SetNextItemWidth(220);
  if (ImGui::BeginCombo("exercise", exercise().title.c_str())) {
    for (std::size_t i = 0; i < course_->exercises.size(); ++i)
      if (ImGui::Selectable(course_->exercises[i].title.c_str(), i == exercise_)) choose(i, 0);
    ImGui::EndCombo();
  }
  probe.item("train_exercise");
  const training::ExerciseProgress* p = progress();
  const int open = p ? p->level_reached : 1;
  for (const training::ExerciseLevel& L : exercise().levels) {
    ImGui::SameLine();
    const std::string label = "L" + std::to_string(L.level);
    if (L.level > open) ImGui::BeginDisabled();
    if (ImGui::RadioButton(label.c_str(), level_ == L.level)) level_ = L.level;
    if (L.level > open) ImGui::EndDisabled();
  }
  int g = int(guidance_);
  ImGui::TextUnformatted("guidance");
  ImGui::SameLine();
  ImGui::RadioButton("auto", &g, int(Guidance::automatic));
  ImGui::SameLine();
  ImGui::RadioButton("on", &g, int(Guidance::on));
  ImGui::SameLine();
  ImGui::RadioButton("off", &g, int(Guidance::off));
  guidance_ = Guidance(g);
  if (running) ImGui::EndDisabled();

  // What to do.
  const training::Exercise& ex = exercise();
  ImGui::PushTextWrapPos(0);
  ImGui::TextColored(color4(colors::panel_label), "%s", ex.skill.c_str());
  ImGui::TextUnformatted(ex.instructions.c_str());
  ImGui::TextDisabled("Pass: %s", ex.pass_criteria.c_str());
  ImGui::PopTextWrapPos();
  if (ex.kind == training::ExerciseKind::discriminate) {
    ImGui::SetNextItemWidth(120);
    const int regions = int(std::max(ex.levels[std::size_t(level_ - 1)].region_moduli_Pa.size(),
                                     ex.levels[std::size_t(level_ - 1)].region_work_J_per_m2.size()));
    ImGui::SliderInt("answer: region", &answer_, 0, std::max(regions - 1, 0));
  }

  // Start / stop.
  if (!running) {
    if (ImGui::Button("Start attempt", {160, 0})) run_error_ = start();
    probe.item("train_start");
  } else {
    ImGui::PushStyleColor(ImGuiCol_Button, colors::fault_banner);
    if (ImGui::Button("Stop and score", {160, 0})) finish();
    ImGui::PopStyleColor();
    probe.item("train_stop");
  }
  if (!run_error_.empty()) ImGui::TextColored(color4(colors::fault), "%s", run_error_.c_str());

  // The master, with the hand on it.
  MasterView v;
  if (run_) {
    const training::AttemptSample& s = run_->latest();
    v.position_m = s.master_x_m, v.operator_force_N = s.hand_F_N, v.alpha_f_slave_F_N = s.felt_F_N;
    v.contact = s.contact;
  }
  const haptics::LinearMotorParams motor;
  v.travel_m = 0.5 * (motor.max_position_m - motor.min_position_m);
  v.cursor_m = v.position_m + v.operator_force_N / 500.0;  // the finger's spring, drawn
  MasterWidget& master = session_.master_widget();
  master.draw(v, {ImGui::GetContentRegionAvail().x, 170}, run_ && !ImGui::GetIO().WantTextInput, host_.fonts().large);
  probe.rect("master", master.rect());
  if (run_) live_readouts();  // (the buttons above may have started or ended it)
  else if (result_) result_card();
  guidance_text();
}

void TrainMode::live_readouts() {
  const training::AttemptSample& s = run_->latest();
  const training::ExerciseLevel& L = run_->level();
  ImGui::PushFont(host_.fonts().mono);
  ImGui::Text("t %6.1f / %.0f s   guidance %.0f %%", s.t_s, L.time_limit_s, 100 * run_guidance_);
  ImGui::Text("gap %s   F_s %s", si_text(s.gap_m, "m").c_str(), si_text(s.slave_F_N, "N").c_str());
  if (s.depth_m > 0) ImGui::Text("depth %s", si_text(s.depth_m, "m").c_str());
  if (s.remaining_m != 0) ImGui::Text("to target %s", si_text(s.remaining_m, "m").c_str());
  const int damage = run_->damage_events();
  ImGui::TextColored(color4(damage ? colors::fault : colors::ok), "tip damage %d   radius %s", damage,
                     si_text(s.tip_radius_m, "m").c_str());
  ImGui::PopFont();
}

void TrainMode::result_card() {
  const training::Attempt& a = *result_;
  ImGui::Separator();
  const ImVec2 top = ImGui::GetCursorScreenPos();
  ImGui::PushFont(host_.fonts().large);
  ImGui::TextColored(color4(a.passed ? colors::ok : colors::fault), "%s  %.0f / 100", a.passed ? "PASSED" : "FAILED",
                     a.score);
  ImGui::PopFont();
  ImGui::TextDisabled("%s level %d, pass score %.0f, guidance %.0f %%", result_exercise_.c_str(), a.level,
                      a.pass_score, 100 * a.guidance);
  const training::AttemptMetrics& m = a.metrics;
  if (ImGui::BeginTable("##metrics", 2, ImGuiTableFlags_SizingStretchProp)) {
    auto row = [](const std::string& key, const std::string& text) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%s", key.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(text.c_str());
    };
    row("time_s", metric_text("time_s", m.time_s));
    row("peak_force_N", metric_text("peak_force_N", m.peak_force_N));
    row("tip_damage_events", std::to_string(m.tip_damage_events));
    row("position_error_m", metric_text("position_error_m", m.position_error_m));
    row("path_length_m", metric_text("path_length_m", m.path_length_m));
    row("normalized_jerk", metric_text("normalized_jerk", m.normalized_jerk));
    for (const auto& [k, v] : m.extra) row(k, metric_text(k, v));
    ImGui::EndTable();
  }
  ImGui::PushTextWrapPos(0);
  for (const std::string& f : a.failures) ImGui::TextColored(color4(colors::warn), "- %s", f.c_str());
  ImGui::PopTextWrapPos();
  const ImVec2 bottom = ImGui::GetCursorScreenPos();
  host_.probe().rect("train_card", {top.x, top.y, top.x + ImGui::GetContentRegionAvail().x, bottom.y});
}

// The instructor's word: where the trainee stands and what comes next.
void TrainMode::guidance_text() {
  const training::ExerciseProgress* p = progress();
  if (!p) return;
  ImGui::Separator();
  ImGui::PushTextWrapPos(0);
  ImGui::TextColored(color4(colors::panel_label), "Instructor");
  const training::Exercise& ex = exercise();
  if (p->proficient) {
    ImGui::Text("Proficient in %s at its last level (%d attempts, best %.0f).", ex.id.c_str(), p->attempts,
                p->best_score);
  } else {
    ImGui::Text("Level %d: %d of %d passes in a row (%d attempts, best %.0f, %d damage events).", p->level_reached,
                p->streak, p->passes_needed, p->attempts, p->best_score, p->damage_events);
    ImGui::Text("Next attempt's guidance %.0f %% (it fades as you pass).", 100 * p->guidance);
  }
  ImGui::TextDisabled("%s", training::proficiency_text(ex, level_).c_str());
  ImGui::PopTextWrapPos();
}

void TrainMode::plots(ImVec2 size) {
  // The attempt's tip force (and the level's force window) and gap; the
  // exercise's learning curve with the level's pass score.
  PlotSeries force{"F_s", "slave_F_N", colors::slave, t_s_, slave_F_N_};
  plot_force_.series = {force};
  plot_gap_.series = {{"h", "gap_m", colors::surface, t_s_, gap_m_}};
  if (course_) {
    const training::ExerciseLevel& L = exercise().levels[std::size_t(level_ - 1)];
    if (L.target_force_N > 0 && !t_s_.empty()) {
      const std::vector<double> t = {t_s_.front(), t_s_.back()};
      plot_force_.series.push_back({"window", "window_top_N", colors::ok, t,
                                    {L.target_force_N + L.force_tolerance_N, L.target_force_N + L.force_tolerance_N},
                                    true});
      plot_force_.series.push_back({"", "window_bottom_N", colors::ok, t,
                                    {L.target_force_N - L.force_tolerance_N, L.target_force_N - L.force_tolerance_N},
                                    true});
    }
    PlotSeries score{"score", "score", colors::master, {}, {}, false, true},
        passed{"passed", "passed_score", colors::ok, {}, {}, false, true};
    for (const training::AttemptRow& r : rows_)
      if (r.exercise == exercise().id) {
        const double n = double(score.x.size() + 1);
        score.x.push_back(n), score.y.push_back(r.score);
        if (r.passed) passed.x.push_back(n), passed.y.push_back(r.score);
      }
    const double pass = training::pass_score(exercise().id, level_);
    // Scores 0..100 over the attempts, half an attempt of margin each side:
    // every point inside the frame, below the legend.
    const double last = std::max(1.0, double(score.x.size())) + 0.5;
    plot_curve_.series = {score, passed, {"pass L" + std::to_string(level_), "pass_score", colors::warn, {0.5, last},
                                          {pass, pass}, true}};
    plot_curve_.auto_fit_y = false;
    plot_curve_.set_view({0.5, last}, {0, 115});
  }
  UiProbe& probe = host_.probe();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float w = std::floor((size.x - 2 * gap) / 3);
  plot_force_.draw("##train_force", {w, size.y});
  probe.rect("plot_train_force", plot_force_.rect());
  ImGui::SameLine();
  plot_gap_.draw("##train_gap", {w, size.y});
  probe.rect("plot_train_gap", plot_gap_.rect());
  ImGui::SameLine();
  plot_curve_.draw("##train_curve", {size.x - 2 * w - 2 * gap, size.y});
  probe.rect("plot_train_curve", plot_curve_.rect());
  for (Plot* p : {&plot_force_, &plot_gap_, &plot_curve_}) host_.export_plot(*p);
}

std::optional<ModeStatus> TrainMode::status() const {
  char loop[96], clock[64];
  if (run_) {
    std::snprintf(loop, sizeof loop, "attempt %s L%d: 1000 Hz on the UI's frames", exercise().id.c_str(), level_);
    std::snprintf(clock, sizeof clock, "t %.1f s", run_->time_s());
  } else {
    std::snprintf(loop, sizeof loop, "training: %s", course_ ? "no attempt running" : "no course");
    std::snprintf(clock, sizeof clock, "%zu attempts", rows_.size());
  }
  return ModeStatus{loop, clock, 0};
}

// `do train exercise ID [LEVEL] | trainee NAME | db FILE | guidance auto|on|off
// | answer K | start | stop` (checked by script_actions.cpp).
std::optional<std::string> TrainMode::action(const std::string& name, const std::vector<std::string>& args) {
  if (name != "train") return std::nullopt;
  if (!course_) return course_error_;
  const std::string& sub = args[0];
  if (sub == "start") {
    if (host_.active_mode() != ModeKind::train) host_.switch_mode(ModeKind::train);
    return start();
  }
  if (sub == "stop") {
    if (!run_) return std::string("no attempt is running");
    finish();
    return std::string();
  }
  if (run_) return "'train " + sub + "' waits until the attempt is over";
  if (sub == "exercise") {
    for (std::size_t i = 0; i < course_->exercises.size(); ++i)
      if (course_->exercises[i].id == args[1]) {
        choose(i, args.size() > 2 ? int(action_number(args, 2)) : 0);
        return std::string();
      }
    return "no exercise '" + args[1] + "' (" + course_->exercise_ids() + ")";
  }
  if (sub == "trainee" || sub == "db") {
    if (sub == "trainee") std::snprintf(trainee_, sizeof trainee_, "%s", args[1].c_str());
    else db_path_ = args[1];
    db_error_ = open_record();
    choose(exercise_, 0);
    return db_error_;
  }
  if (sub == "guidance") {
    guidance_ = args[1] == "on" ? Guidance::on : args[1] == "off" ? Guidance::off : Guidance::automatic;
    return std::string();
  }
  if (sub == "answer") {
    answer_ = int(action_number(args, 1)) - 1;
    return std::string();
  }
  return "unknown train action '" + sub + "'";
}

void TrainMode::readouts(UiProbe& probe) const {
  if (!course_) return;
  probe.value("train_exercise", exercise().id);
  probe.value("train_level", double(level_));
  probe.value("train_running", run_ != nullptr);
  probe.value("train_attempts", double(rows_.size()));
  if (const training::ExerciseProgress* p = progress()) {
    probe.value("train_streak", double(p->streak));
    probe.value("train_next_guidance", p->guidance);
  }
  if (run_) {
    const training::AttemptSample& s = run_->latest();
    probe.value("train_t_s", s.t_s);
    probe.value("train_gap_m", s.gap_m);
    probe.value("train_slave_F_N", s.slave_F_N);
    probe.value("train_damage", double(run_->damage_events()));
  }
  probe.value("train_result", result_.has_value());
  if (result_) {
    probe.value("train_passed", result_->passed);
    probe.value("train_score", result_->score);
    probe.value("train_time_s", result_->metrics.time_s);
    probe.value("train_peak_force_N", result_->metrics.peak_force_N);
    probe.value("train_damage_events", double(result_->metrics.tip_damage_events));
    probe.value("train_attempt_id", double(result_id_));
  }
}

}  // namespace telenano::app::gui

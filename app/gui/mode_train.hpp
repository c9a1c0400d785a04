// Training (issue 15): the course of app/training (docs/training.md) with the
// trainee's own hand on the virtual master. The trainee picks an exercise
// and a level of the course, reads the instructions, runs the attempt with
// the master widget (the finger's force is the hand on the arm), watches the
// live metrics, then sees the result card (score against the level's
// proficiency benchmark, the metrics, why it failed), the learning curve of
// that exercise and the instructor's guidance from the trainee's record (the
// SQLite database of `telenano train`: level open, streak of passes, the
// fixtures' strength for the next attempt). Each finished attempt is
// recorded there, as `telenano train run --trainee` records one.
//
// The attempt runs on the UI thread, a frame's worth of ticks at a time
// (training::AttemptRun, real time, at most kMaxFrameStep_s a frame: a slow
// frame slows the attempt instead of jumping it).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/mode.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/session_host.hpp"
#include "app/training/attempt.hpp"
#include "app/training/progress.hpp"
#include "app/training/training_db.hpp"
#include "physics/core/json.hpp"

namespace telenano::app::gui {

// The hand on the master: the finger's force from the master widget (or
// `do finger`), set once a frame.
class FingerHand final : public haptics::Operator {
 public:
  double force_N(double, double, double) noexcept override { return F_N; }
  double F_N = 0;
};

class TrainMode final : public GuiMode {
 public:
  TrainMode(ModeHost& host, SessionHost& session);
  ~TrainMode() override;
  ModeKind kind() const override { return ModeKind::train; }
  void enter() override;
  void leave() override;
  void pull() override;
  void controls() override;
  void plots(ImVec2 size) override;
  ModeLayout layout() const override { return {"2-D", "OM  optical microscope", 0.30f}; }
  std::optional<ModeStatus> status() const override;
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args) override;
  void readouts(UiProbe& probe) const override;

  static constexpr double kMaxFrameStep_s = 0.1;  // attempt time stepped in one frame, at most

 private:
  enum class Guidance { automatic, on, off };
  const training::Exercise& exercise() const;
  const training::ExerciseProgress* progress() const;  // the chosen exercise's (nullptr: no record)
  // Opens the trainee's record (db_path_) and reads it again; "" or why not.
  std::string open_record();
  void choose(std::size_t exercise, int level);  // level 0: the one the record opens
  std::string start();
  void finish();  // scores, records and shows the running attempt
  void result_card();
  void guidance_text();
  void live_readouts();

  ModeHost& host_;
  SessionHost& session_;
  const training::Course* course_ = nullptr;
  std::string course_error_;
  std::size_t exercise_ = 0;
  int level_ = 1;
  Guidance guidance_ = Guidance::automatic;
  int answer_ = 0;  // discriminate: the region judged (0-based)
  char trainee_[64] = "trainee";
  std::string db_path_;
  std::unique_ptr<training::TrainingDb> db_;
  std::string db_error_;
  std::vector<training::AttemptRow> rows_;           // the trainee's attempts, oldest first
  std::vector<training::ExerciseProgress> progress_; // per exercise of the course
  // The attempt.
  FingerHand hand_;
  std::unique_ptr<training::AttemptRun> run_;
  std::string run_error_;
  double run_guidance_ = 0;
  std::optional<training::Attempt> result_;
  std::string result_exercise_;
  std::int64_t result_id_ = 0;
  // The attempt's signals (slave side), for the plots.
  std::vector<double> t_s_, slave_F_N_, gap_m_, hand_F_N_;
  Plot plot_force_, plot_gap_, plot_curve_;
};

}  // namespace telenano::app::gui

// `--record FILE.tnrec` of `telenano push` (issue 17): the simulated push
// written in the session-recording format (haptics/session/recording.hpp)
// with mode "push", one sample and one particle frame per history row, so
// that `telenano replay` and the app's replay show it like a touch.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "physics/core/json.hpp"

#include "physics/params/params.hpp"
#include "physics/pushing/push_simulator.hpp"

namespace telenano::app {

// The particle on the sample (from its start; the push along
// push_direction_on_sample of the model's phi) and its state.
struct PushRecordingMeta {
  std::string preset;   // the set's name (or file)
  double distance_m = 0;
};
void write_push_recording(const std::string& path, const physics::PushModel& model,
                          const std::vector<physics::PushSample>& history, const PushRecordingMeta& meta);

// A pushing session recorded as it runs (`telenano assemble --record`):
// each tick the tip over the sample, its height, the deflection and every
// particle (pushing: the index of the one in contact, -1 none); the task
// steps and the plan as events. For callers without the haptics component.
struct SessionParticle {
  Eigen::Vector2d center_m{0, 0};
};
class PushSessionRecorder {
 public:
  PushSessionRecorder(const std::string& path, const json::Value& meta);  // FileError
  ~PushSessionRecorder();
  void add(double t_s, const Eigen::Vector2d& tip_over_sample_m, double tip_height_m, double deflection_V,
           const std::vector<SessionParticle>& particles, int pushing);
  void event(double t_s, const json::Value& event);
  void close();  // FileError

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telenano::app

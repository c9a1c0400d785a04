// A 3-DOF tele-push (push-3d) in the session-recording format
// (haptics/session/recording.hpp), written by `telenano teleop --scenario
// push-3d --record` and the app's 3-DOF mode, read back by the app's replay:
// per tick a sample (the z axis in the 1-DOF columns, the normal signal, the
// tip's height as the gap, the tip over the sample, the substrate contact),
// the axes block (every axis' master and slave positions and forces, the
// motor forces, the torsional channel) and the particle (position, turn,
// contact state, the in-plane force on it).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "haptics/session/recording.hpp"
#include "haptics/session/teleoperator3d.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

// The header's push-3d keys: mode, controller, the scalings per axis, the
// particle's radius (meta for RecordingWriter).
struct Push3dRecordingMeta {
  std::string scenario = "push-3d", preset, controller, end = "single-process";
  std::array<double, 3> alpha_p{}, alpha_f{};
  double particle_radius_m = 0, tip_radius_m = 0;
};
json::Value push3d_recording_header(const Push3dRecordingMeta& meta);

// One tick: its sample, axes and particle records (the particle's state from
// the contacts; sliding wins over rolling when both slip).
void add_push3d_tick(RecordingWriter& writer, const Teleop3dRecord& record, const Push3dRecordingMeta& meta);

// Whether the recording is of a 3-DOF tele-push (header mode "push-3d").
bool is_push3d_recording(const Recording& recording);
// The ticks back. A sample without its axes block (push-3d files written
// before it) gives z from the 1-DOF columns and x, y zero.
std::vector<Teleop3dRecord> push3d_records(const Recording& recording);
// The header's scalings, particle and tip radius (0 where absent).
Push3dRecordingMeta push3d_recording_meta(const Recording& recording);

}  // namespace telenano::haptics

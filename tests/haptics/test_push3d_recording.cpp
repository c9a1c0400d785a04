// The 3-DOF block of session recordings (issue 17, push-3d recorded and
// replayed): a push-3d run written tick by tick reads back with every axis'
// master and slave positions and forces bit for bit; files written by the
// code before the block (committed under tests/haptics/data/, written by
// `telenano teleop --record` of that code) read exactly as they did; damage
// to an axes record loses that record only.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "haptics/session/push3d_recording.hpp"
#include "haptics/session/push3d_scenario.hpp"
#include "haptics/session/recording.hpp"
#include "physics/core/error.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/common/preset_params.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {

const std::string kData = TELENANO_SOURCE_DIR "/tests/haptics/data/";

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("telenano-test-push3d-rec-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The run the scenario makes (14 s: lands, pushes the particle), once.
const Push3dRun& push_run() {
  static const Push3dRun run = [] {
    const Push3dSetup s = push3d_setup();
    Push3dRunOptions o;
    o.duration_s = s.duration_s;
    return run_push3d(s, test_util::preset_params(s.preset, s.preset_overrides), o);
  }();
  return run;
}

Push3dRecordingMeta meta_of(const Push3dRun& run) {
  Push3dRecordingMeta m;
  m.controller = "frs";
  m.particle_radius_m = run.particle_radius_m, m.tip_radius_m = run.tip_radius_m;
  for (std::size_t k = 0; k < 3; ++k) m.alpha_p[k] = run.summary.axes[k].alpha_p, m.alpha_f[k] = run.summary.axes[k].alpha_f;
  return m;
}

std::string write_run(const std::string& name, const Push3dRun& run) {
  const std::string path = temp_path(name);
  const Push3dRecordingMeta m = meta_of(run);
  RecordingWriter w(path, push3d_recording_header(m));
  for (const Teleop3dRecord& r : run.records) add_push3d_tick(w, r, m);
  w.close();
  return path;
}

void expect_same_tick(const Teleop3dRecord& a, const Teleop3dRecord& b, std::size_t k) {
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(same_bits(a.master_x_m[i], b.master_x_m[i])) << "tick " << k << " x_m axis " << i;
    ASSERT_TRUE(same_bits(a.master_F_N[i], b.master_F_N[i])) << "tick " << k << " F_m axis " << i;
    ASSERT_TRUE(same_bits(a.master_tau_N[i], b.master_tau_N[i])) << "tick " << k << " tau_m axis " << i;
    ASSERT_TRUE(same_bits(a.slave_x_m[i], b.slave_x_m[i])) << "tick " << k << " x_s axis " << i;
    ASSERT_TRUE(same_bits(a.slave_F_N[i], b.slave_F_N[i])) << "tick " << k << " F_s axis " << i;
  }
  for (auto f : {&Teleop3dRecord::t_s, &Teleop3dRecord::normal_V, &Teleop3dRecord::lateral_V,
                 &Teleop3dRecord::zeta_lateral_m, &Teleop3dRecord::tip_height_m, &Teleop3dRecord::tip_x_m,
                 &Teleop3dRecord::tip_y_m, &Teleop3dRecord::particle_x_m, &Teleop3dRecord::particle_y_m,
                 &Teleop3dRecord::particle_angle_rad, &Teleop3dRecord::compute_s})
    ASSERT_TRUE(same_bits(a.*f, b.*f)) << "tick " << k;
  ASSERT_EQ(a.substrate_contact, b.substrate_contact) << k;
  ASSERT_EQ(a.particle_contact, b.particle_contact) << k;
  ASSERT_EQ(a.particle_sliding, b.particle_sliding) << k;
  // (Both slipping at once is stored as sliding: the state is one of four.)
  if (!(a.particle_sliding && a.particle_rolling)) {
    ASSERT_EQ(a.particle_rolling, b.particle_rolling) << k;
  }
  ASSERT_EQ(a.fault, b.fault) << k;
}

std::string slurp(const std::string& p) { return test_cli::slurp(p); }

}  // namespace

// Replay equals record, per axis: every tick of a push-3d run that lands and
// pushes the particle comes back bit for bit on x, y and z.
TEST(Push3dRecording, EveryAxisRoundTripsBitForBit) {
  const Push3dRun& run = push_run();
  ASSERT_GT(run.summary.pushed_m, 1e-6);  // the run pushes: x and y carry forces, not zeros
  const Recording rec = read_recording(write_run("push3d.tnrec", run));
  EXPECT_TRUE(rec.complete()) << rec.tail;
  ASSERT_TRUE(is_push3d_recording(rec));
  EXPECT_EQ(rec.axes_frames.size(), run.records.size());
  const std::vector<Teleop3dRecord> back = push3d_records(rec);
  ASSERT_EQ(back.size(), run.records.size());
  double max_lateral_F = 0;
  for (std::size_t k = 0; k < back.size(); ++k) {
    expect_same_tick(run.records[k], back[k], k);
    max_lateral_F = std::max({max_lateral_F, std::abs(back[k].slave_F_N[0]), std::abs(back[k].slave_F_N[1])});
  }
  EXPECT_GT(max_lateral_F, 1e-8);  // the push's in-plane force is there (tens of nN and more)
  const Push3dRecordingMeta m = push3d_recording_meta(rec);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(m.alpha_p[k], run.summary.axes[k].alpha_p);
    EXPECT_EQ(m.alpha_f[k], run.summary.axes[k].alpha_f);
  }
  EXPECT_EQ(m.particle_radius_m, run.particle_radius_m);
}

// Files written by the code before the axes block (a push-3d run and a
// touch, 200 Hz, committed): they read completely, with no axes frames,
// and `telenano replay -o` writes the very CSV that code wrote for them
// (committed beside them), byte for byte.
TEST(Push3dRecording, FilesFromBeforeTheBlockReadExactlyAsBefore) {
  for (const char* name : {"push3d-v1", "touch-v1"}) {
    const Recording rec = read_recording(kData + name + ".tnrec");
    EXPECT_TRUE(rec.complete()) << name << ": " << rec.tail;
    EXPECT_TRUE(rec.axes_frames.empty()) << name;
    EXPECT_EQ(rec.header.find("axis_columns"), nullptr) << name;
    const std::string csv = temp_path(std::string(name) + ".csv");
    const auto r = test_cli::run({"replay", kData + name + ".tnrec", "-o", csv});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(json::parse(r.out).find("axes_frames"), nullptr) << name;
    EXPECT_EQ(slurp(csv), slurp(kData + name + ".replay.csv")) << name;
  }
  // The old push-3d file in the app's replay: z from the 1-DOF columns
  // (the old code's teleop CSV, committed, says what they held), x, y zero.
  const Recording old = read_recording(kData + "push3d-v1.tnrec");
  ASSERT_TRUE(is_push3d_recording(old));
  const std::vector<Teleop3dRecord> back = push3d_records(old);
  std::stringstream log(slurp(kData + "push3d-v1.teleop.csv"));
  std::string line;
  std::getline(log, line);
  ASSERT_EQ(line.rfind("t_s,x_m_m,y_m_m,z_m_m,F_m_x_N,F_m_y_N,F_m_z_N,x_s_m,y_s_m,z_s_m,F_s_x_N,F_s_y_N,F_s_z_N", 0), 0u);
  std::size_t k = 0;
  for (; std::getline(log, line); ++k) {
    std::vector<double> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(std::stod(c));
    ASSERT_LT(k, back.size());
    EXPECT_EQ(back[k].t_s, cells[0]) << k;
    EXPECT_EQ(back[k].master_x_m[2], cells[3]) << k;   // z_m_m
    EXPECT_EQ(back[k].slave_F_N[2], cells[12]) << k;   // F_s_z_N
    EXPECT_EQ(back[k].particle_x_m, cells[22]) << k;   // p0_x_m
    EXPECT_EQ(back[k].master_x_m[0], 0.0) << k;        // x was not recorded then
  }
  EXPECT_EQ(k, back.size());
}

// A flipped byte inside one axes record loses that record alone (the
// reader resynchronises on the next one): its sample and every other
// tick's axes stay.
TEST(Push3dRecording, ADamagedAxesRecordLosesOnlyItself) {
  Push3dRun run;
  run.records.assign(push_run().records.begin(), push_run().records.begin() + 50);
  const std::string path = write_run("damaged.tnrec", run);
  std::string bytes = slurp(path);
  const Recording clean = read_recording_bytes(bytes, path);
  ASSERT_EQ(clean.axes_frames.size(), 50u);
  // The 20th axes record: type byte 5 after the 20th sample; flip a value byte.
  const std::size_t per_tick = (4 + 1 + 8 * kSampleColumnCount + 4) + (4 + 1 + 8 * kAxisColumnCount + 4) +
                               (4 + 1 + 4 + 8 * kParticleFieldCount + 4);
  const std::size_t first = bytes.size() - 50 * per_tick - (4 + 1 + 16 + 4);
  const std::size_t axes_at = first + 20 * per_tick + (4 + 1 + 8 * kSampleColumnCount + 4);
  ASSERT_EQ(bytes[axes_at + 4], char(5));
  bytes[axes_at + 4 + 1 + 8 * 3] ^= 0x40;
  const Recording damaged = read_recording_bytes(bytes, path);
  EXPECT_EQ(damaged.samples.size(), 50u);
  EXPECT_EQ(damaged.particle_frames.size(), 50u);
  EXPECT_EQ(damaged.axes_frames.size(), 49u);
  ASSERT_EQ(damaged.lost.size(), 1u);
  EXPECT_TRUE(damaged.tail.empty()) << damaged.tail;
  for (const AxesFrame& f : damaged.axes_frames) EXPECT_NE(f.sample_index, 20u);
}

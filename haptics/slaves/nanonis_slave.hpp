// A SPECS Nanonis controller as the slave, over its TCP programming
// interface (haptics/nanonis/: the protocol exactly as its document gives it).
//
// Connection (one for the link, one for procedures; the controller serves
// up to four): Signals.NamesGet finds the rig file's z and deflection
// signals; ZCtrl.LimitsGet gives the z range; ZCtrl.OnOffSet switches the Z
// controller off (checked with ZCtrl.OnOffGet) for as long as the slave
// drives z; FolMe.SpeedSet sets the lateral speed to the slave's xy slew limit.
//
// Model-mediated teleoperation: a TCP round trip costs up to milliseconds,
// so the 1 kHz loop never waits on it. The link runs on its own thread
// (1 kHz): it sends the newest z reference (ZCtrl.ZPosSet) and lateral
// target (FolMe.XYPosSet, no wait), reads z and the deflection
// (Signals.ValsGet) and now and then the lateral position (FolMe.XYPosGet),
// and times every round trip. The loop renders forces from a local Nano
// Simulator (the scenario's parameter set) driven by the same references
// and kept in step with the measurements: each one is compared with the
// model's state at the time the controller had the same reference, and the
// offset between the slave's z and the model's moves by a fraction of the
// mismatch - of force over k_c when either side presses, of z when neither
// does. status() reports the link's rate and latency (median, p99) and the
// model's rms force error against the measured forces.
//
// Safety: the slave_guard.hpp limits before every reference; a fault (the
// link lost, a reply late, out of order or malformed, a link too slow, NaN,
// the deflection saturated, the controller's error status, or the loop's
// retreat()) latches, stops the references and withdraws the tip
// (ZCtrl.Withdraw, on a fresh connection when the old one may be out of
// step). close() stops the link and backs z off by the retreat distance
// (withdrawn instead after a fault). Slave z = nanonis_z_sign * Z.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "haptics/loop/triple_buffer.hpp"
#include "haptics/nanonis/client.hpp"
#include "haptics/slaves/dry_run.hpp"
#include "haptics/slaves/latency_ring.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "haptics/slaves/rig_file.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "haptics/slaves/slave_guard.hpp"
#include "physics/params/params.hpp"

namespace telenano::haptics {

struct NanonisSlaveOptions {
  std::string host = "127.0.0.1";
  int port = 6501;
  DryRunLog* dry_run = nullptr;                   // not owned
  const physics::Params* model_params = nullptr;  // the local model's set (required)
  NanoSimulatorOptions model;                     // its sample and seeds
  double connect_timeout_s = 2;
  double io_period_s = 1e-3;                      // the link thread's pace
};

// A measurement of the link, as the loop sees it (plain data, triple-buffered).
struct NanonisMeasurement {
  std::uint64_t seq = 0;
  double t_s = 0;          // steady-clock time of the reply's midpoint since the slave opened [s]
  double request_t_s = 0;  // when its request went out [s]
  // The model's time with the same history: when the loop issued the z
  // reference the controller had, plus the time since it arrived there [s].
  double model_t_s = 0;
  double z_m = 0, deflection_V = 0, x_m = 0, y_m = 0;
};

class NanonisSlave final : public SlaveDevice {
 public:
  // Connects and prepares the controller; telenano::InputError (one line)
  // when it cannot (no server, a signal missing, the Z controller stays on).
  NanonisSlave(const RigConfig& rig, const NanonisSlaveOptions& options);
  ~NanonisSlave() override;

  const SlaveSpecs& specs() const override { return specs_; }
  SlaveSample read() noexcept override { return sample_; }
  void command_z(double z_m) noexcept override;
  void hold() noexcept override {}
  void set_xy(double x_m, double y_m) noexcept override;
  void advance(double t_s, double dt_s) noexcept override;
  SlaveTruth truth() const noexcept override;
  void retreat() noexcept override;

  SlaveSample measure() override;
  double deflection_burst(double rate_hz, std::size_t n, std::vector<double>& volts_out) override;
  void set_soft_limit(double z_max_m) override;
  SlaveStatus status() const override;
  void close() noexcept override;
  // Before the loop: the local model starts where the tip is (its gap from
  // the approach's contact, or pressing with the measured force).
  void begin_loop() override;


 private:
  void io_main();
  void io_iteration(nanonis::Client& link, std::uint64_t iteration);
  void fail(std::uint32_t bit, const std::string& message) noexcept;
  void withdraw_now() noexcept;
  bool send_set(nanonis::Client& link, const char* what, double value, const char* unit);
  double now_s() const noexcept;
  void build_model(double gap_m, double preload_N, double x_m, double y_m);
  void correct_model(const NanonisMeasurement& m) noexcept;
  SlaveSample sample_of(const NanonisMeasurement& m) const noexcept;

  RigConfig rig_;
  NanonisSlaveOptions options_;
  SlaveSpecs specs_;
  SlaveGuard guard_;
  std::int32_t z_index_ = -1, deflection_index_ = -1;
  std::chrono::steady_clock::time_point start_;

  // Procedures' own connection.
  mutable std::mutex proc_mutex_;
  std::unique_ptr<nanonis::Client> proc_;

  // Loop -> link.
  std::atomic<double> z_command_m_{0}, z_command_t_s_{0}, x_command_m_{0}, y_command_m_{0};
  std::atomic<std::uint64_t> z_seq_{0}, xy_seq_{0};
  std::atomic<bool> withdraw_requested_{false}, withdrawn_{false}, stop_{false};
  // Link -> loop and procedures.
  TripleBuffer<NanonisMeasurement> measurements_;
  mutable std::mutex status_mutex_;
  std::condition_variable measured_;
  NanonisMeasurement newest_;             // under status_mutex_ (procedures)
  LatencyRingOf<16384> latencies_;       // the requests' round trips [s] (the I/O thread writes)
  std::string withdraw_note_;             // under status_mutex_: why the withdraw failed
  std::uint64_t requests_ = 0;
  double rate_hz_ = 0;
  std::thread io_;
  // The link thread's own bookkeeping.
  std::uint64_t sent_z_seq_ = 0, sent_xy_seq_ = 0;
  double issue_t_ = 0, arrive_t_ = 0;

  // Loop side: the local model and its history.
  std::unique_ptr<NanoSimulatorSlave> model_;
  double model_offset_m_ = 0;             // model stage z = slave z + offset
  double contact_z_m_ = 0;
  bool contact_known_ = false;
  struct HistoryEntry {
    double t_s, force_N, z_m, offset_m;
  };
  static constexpr std::size_t kHistory = 4096;
  std::vector<HistoryEntry> history_;
  std::size_t history_next_ = 0, history_count_ = 0;
  NanonisMeasurement last_used_;
  double model_error_sum2_ = 0;
  std::atomic<std::uint64_t> model_error_count_{0};  // status() reads it from any thread
  std::atomic<double> model_rms_N_{0};
  double x_reference_m_ = 0, y_reference_m_ = 0, dt_s_ = 1e-3;
  double x_offset_m_ = 0, y_offset_m_ = 0;  // controller X, Y = sample x, y + offset
  double z_mismatch_s_ = 0;                 // how long the model's z has been out of step
  SlaveSample sample_;
};

}  // namespace telenano::haptics

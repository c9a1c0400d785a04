// The thesis' own rig as the slave (Ch. 3), written once against the Daq
// (haptics/slaves/daq.hpp), so that the same code drives a Comedi board and
// the simulated board:
//  - z and x, y: position references to the P-762.3L controller through the
//    D/A (volts = metres / reference_m_per_V), read back from the LVDT
//    monitors through the A/D (metres = sensor_m_per_V * volts);
//  - the deflection: the bridge amplifier's output V through the A/D, Eq. 3.2
//    with the rig's constants: zeta = S G2 (G1 V_out + V_off) = S V, with
//    V_off written to the amplifier's offset input when the rig has one, or
//    added in software (V + G2 V_off) when not; F_s = k_c zeta;
//  - the slave's own safety (slave_guard.hpp): soft range, soft limit past
//    the contact, slew limits; a fault (an A/D or D/A error, a NaN, an input
//    at the rail of its range, the amplifier saturated, or the loop's
//    retreat()) latches, holds the last safe reference and ramps z away;
//    close() (and the destructor) leaves z retracted.
// Coordinates: z in stage coordinates [0, travel], toward the sample; x, y
// in the sample frame: (x0, y0) is where the stage was when the slave opened.
// With a DryRunLog every value that would go to the D/A goes to the log.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "haptics/slaves/daq.hpp"
#include "haptics/slaves/dry_run.hpp"
#include "haptics/slaves/latency_ring.hpp"
#include "haptics/slaves/rig_file.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "haptics/slaves/slave_guard.hpp"

namespace telenano::haptics {

// Every channel and range of the rig file against the board; telenano::InputError
// naming the first key whose channel or range the board does not have.
void check_rig_channels(const RigConfig& rig, const DaqBoardInfo& board);

struct DaqRigOptions {
  double x0_m = 0, y0_m = 0;     // the sample point under the tip when the slave opens
  DryRunLog* dry_run = nullptr;  // not owned; set: log the writes instead of making them
};

class DaqRigSlave final : public SlaveDevice {
 public:
  // Checks every channel and range against the board (telenano::InputError,
  // one line naming the rig file's key); reads where the stage is and keeps
  // the references there.
  DaqRigSlave(const RigConfig& rig, std::unique_ptr<Daq> daq, const DaqRigOptions& options = {});
  ~DaqRigSlave() override;

  const SlaveSpecs& specs() const override { return specs_; }
  SlaveSample read() noexcept override;
  void command_z(double z_m) noexcept override;
  void hold() noexcept override;
  void set_xy(double x_m, double y_m) noexcept override;
  void advance(double t_s, double dt_s) noexcept override;
  void retreat() noexcept override;
  // The rig's measurement is all it knows: contact when the deflection is
  // past the approach's contact threshold, the gap from the contact z.
  SlaveTruth truth() const noexcept override;

  double deflection_burst(double rate_hz, std::size_t n, std::vector<double>& volts_out) override;
  void set_soft_limit(double z_max_m) override { guard_.set_soft_limit(z_max_m); }
  SlaveStatus status() const override;
  void close() noexcept override;

  const Daq& daq() const { return *daq_; }
  const RigConfig& rig() const { return rig_; }

 private:
  void write_z() noexcept;
  void write_xy() noexcept;
  void write(const DaqChannel& channel, double volts, const char* what) noexcept;
  double software_offset_V() const noexcept { return rig_.has_offset_channel ? 0.0 : rig_.bridge.offset_V; }

  RigConfig rig_;
  std::unique_ptr<Daq> daq_;
  DaqRigOptions options_;
  SlaveSpecs specs_;
  SlaveGuard guard_;
  std::array<DaqChannel, 4> inputs_;      // x, y, z LVDTs, deflection
  std::array<double, 4> rail_low_V_{}, rail_high_V_{};
  double x_start_m_ = 0, y_start_m_ = 0;  // stage x, y when opened
  double dt_s_ = 1e-3;                    // the last tick's length (slew limits)
  SlaveSample sample_;
  bool closed_ = false;
  char target_names_[4][16] = {};          // dry-run targets "ao1.0", ...
  // The A/D reads' durations and the loop time (status() reads them from any thread).
  LatencyRing reads_;
};

}  // namespace telenano::haptics

// The simulated DAQ board: a 16-bit multifunction board (subdevice 0: 16
// A/D channels, ranges +-10/5/2/1 V, 10 us per conversion, multiplexed;
// subdevice 1: 4 D/A channels, +-10 V; subdevice 2: digital I/O) wired as
// the thesis rig (Ch. 3, Fig. 3.3; assets/rigs/thesis-daq-sim.json):
//   D/A 0, 1, 2 -> the P-762.3L controller's x, y, z position inputs (10 um/V:
//                  0-10 V spans the 100 um travel; z toward the sample)
//   D/A 3       -> the deflection amplifier's offset input V_off (Eq. 3.2)
//   A/D 0, 1, 2 <- the x, y, z LVDT monitor outputs (10 um/V)
//   A/D 3       <- the amplifier output V = G2 (G1 V_out + V_off), +-10 V
// Behind the volts, the Nano Simulator (haptics/slaves/nano_simulator_slave.hpp):
// the stage with its analog PI + notch loop and settling (Fig. 3.17, Eq. 3.7),
// the LVDTs' resolution and noise, the cantilever against the sample's
// surface forces and contact with its thermal noise (k_B T of the set), the
// Wheatstone bridge (its sensitivity from the set's S, G1, G2, plus the
// cantilever's own imbalance) and the amplifier's noise and saturation.
// The board quantises every D/A and A/D value to its 16-bit codes and
// clips at its ranges; reading n channels takes n conversion times, during
// which the analog world moves on (advance() then runs the rest of the tick).
// Unwired inputs read the A/D's own noise around 0 V.
// A caller's own analog world (daq_analog_world.hpp) can stand behind the
// same board instead of the Nano Simulator (the task rig's particles, for
// `telenano assemble --slave comedi:sim`).
#pragma once

#include <array>
#include <memory>

#include "haptics/slaves/daq.hpp"
#include "haptics/slaves/daq_analog_world.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/core/seeded_random.hpp"
#include "physics/params/params.hpp"
#include "physics/probe/deflection_electronics.hpp"

namespace telenano::haptics {

struct SimulatedDaqOptions {
  NanoSimulatorOptions world;          // sample, start gap (thermal noise is always on)
  double bridge_imbalance_V = 0;       // the bridge's own offset at zero deflection (V_off nulls it)
  double conversion_time_s = 10e-6;    // per A/D channel (Sec. 3.5)
  double adc_noise_V = 0.3e-3;         // rms noise of the A/D input (about one code at +-10 V)
};

class SimulatedDaq final : public Daq {
 public:
  // The board and wiring are fixed; which channel means what follows the
  // constants below. Throws telenano::InputError for a bad parameter set.
  SimulatedDaq(const physics::Params& truth, const SimulatedDaqOptions& options = {});
  // The board wired the same way to `world` (not owned; it outlives the
  // board); options.world is not used, options.world.seed seeds the A/D noise.
  SimulatedDaq(DaqAnalogWorld& world, const SimulatedDaqOptions& options = {});

  static constexpr int kAnalogIn = 0, kAnalogOut = 1;
  static constexpr int kReference[3] = {0, 1, 2}, kOffset = 3;  // D/A
  static constexpr int kSensor[3] = {0, 1, 2}, kDeflection = 3; // A/D
  static constexpr double kStage_m_per_V = 10e-6;               // controller input and LVDT monitor

  const DaqBoardInfo& info() const override { return info_; }
  bool write_V(const DaqChannel& channel, double volts) noexcept override;
  bool read_V(const DaqChannel* channels, std::size_t n, double* volts) noexcept override;
  void read_burst(const DaqChannel& channel, double rate_hz, std::size_t n, double* volts) override;
  void advance(double dt_s) noexcept override;

  // The analog world, for tests and truth (not what the rig slave sees);
  // only with the Nano Simulator behind the board.
  const NanoSimulatorSlave& world() const { return *world_; }
  double time_s() const noexcept { return time_s_; }
  double written_V(int ao_channel) const noexcept { return ao_V_[std::size_t(ao_channel)]; }

 private:
  double analog_input_V(int channel) noexcept;   // the voltage at an A/D input now
  double convert(const DaqChannel& c, double volts) const noexcept;  // A/D: clip, quantise
  void run(double dt_s) noexcept;                // the analog world for dt

  DaqBoardInfo info_;
  SimulatedDaqOptions options_;
  std::unique_ptr<NanoSimulatorSlave> world_;
  DaqAnalogWorld* external_ = nullptr;  // a caller's world instead of world_
  physics::DeflectionElectronicsParams electronics_;
  double noise_pp_V_ = 0;
  std::array<double, 4> ao_V_{};
  double time_s_ = 0, consumed_s_ = 0;
  core::SeededRandom noise_;
};

}  // namespace telenano::haptics

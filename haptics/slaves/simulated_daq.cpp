#include "haptics/slaves/simulated_daq.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "physics/core/error.hpp"
#include "physics/params/dynamics_params.hpp"

namespace telenano::haptics {

namespace {

DaqBoardInfo simulated_board(double conversion_time_s) {
  DaqBoardInfo b;
  b.device = "sim";
  b.driver = "telenano_sim";
  b.board = "simulated 16-bit DAQ (thesis rig)";
  b.simulated = true;
  DaqSubdeviceInfo ai;
  ai.kind = DaqSubdeviceKind::analog_input;
  ai.channels = 16;
  ai.maxdata = 65535;
  ai.ranges = {{-10, 10}, {-5, 5}, {-2, 2}, {-1, 1}};
  ai.conversion_time_s = conversion_time_s;
  DaqSubdeviceInfo ao;
  ao.kind = DaqSubdeviceKind::analog_output;
  ao.channels = 4;
  ao.maxdata = 65535;
  ao.ranges = {{-10, 10}};
  DaqSubdeviceInfo dio;
  dio.kind = DaqSubdeviceKind::other;
  dio.channels = 8;
  dio.maxdata = 1;
  b.subdevices = {ai, ao, dio};
  return b;
}

NanoSimulatorOptions world_options(NanoSimulatorOptions o) {
  o.thermal_noise = true;
  return o;
}

}  // namespace

SimulatedDaq::SimulatedDaq(const physics::Params& truth, const SimulatedDaqOptions& options)
    : info_(simulated_board(options.conversion_time_s)),
      options_(options),
      world_(std::make_unique<NanoSimulatorSlave>(truth, world_options(options.world))),
      electronics_(physics::deflection_electronics(truth)),
      noise_pp_V_(truth.electronics.noise_pp_V),
      noise_(core::derive_seed(options.world.seed, 0xdac)) {
  electronics_.bridge_offset_V = options.bridge_imbalance_V;
  electronics_.offset_V = 0;  // the offset input is D/A 3
  // At power-on the D/A outputs hold the references of where the stage rests.
  const Eigen::Vector3d at = world_->probe().stage_position_m();
  for (int i = 0; i < 3; ++i) ao_V_[std::size_t(kReference[i])] = at[i] / kStage_m_per_V;
}

SimulatedDaq::SimulatedDaq(DaqAnalogWorld& world, const SimulatedDaqOptions& options)
    : info_(simulated_board(options.conversion_time_s)),
      options_(options),
      external_(&world),
      noise_(core::derive_seed(options.world.seed, 0xdac)) {
  const Eigen::Vector3d at = world.stage_rest_m();
  for (int i = 0; i < 3; ++i) ao_V_[std::size_t(kReference[i])] = at[i] / kStage_m_per_V;
}

bool SimulatedDaq::write_V(const DaqChannel& c, double volts) noexcept {
  if (c.subdevice != kAnalogOut || c.channel < 0 || c.channel >= 4 || c.range != 0) return false;
  const DaqSubdeviceInfo& ao = info_.subdevices[kAnalogOut];
  ao_V_[std::size_t(c.channel)] = code_to_volts(volts_to_code(volts, ao.ranges[0], ao.maxdata), ao.ranges[0], ao.maxdata);
  if (external_) {
    external_->command_stage(Eigen::Vector3d(ao_V_[0], ao_V_[1], ao_V_[2]) * kStage_m_per_V);
    return true;
  }
  world_->command_stage(ao_V_[0] * kStage_m_per_V, ao_V_[1] * kStage_m_per_V, ao_V_[2] * kStage_m_per_V);
  electronics_.offset_V = ao_V_[kOffset];
  return true;
}

double SimulatedDaq::analog_input_V(int channel) noexcept {
  const double adc_noise = options_.adc_noise_V * noise_.fast_gaussian();
  if (external_) {
    for (int i = 0; i < 3; ++i)
      if (channel == kSensor[i]) return external_->stage_measured_m()[i] / kStage_m_per_V + adc_noise;
    if (channel == kDeflection) return external_->deflection_output_V(ao_V_[kOffset]) + adc_noise;
    return adc_noise;
  }
  for (int i = 0; i < 3; ++i)
    if (channel == kSensor[i]) return world_->probe().stage_measured_m()[i] / kStage_m_per_V + adc_noise;
  if (channel == kDeflection) {
    const physics::ProbeTruth& t = world_->probe().truth();
    const double noise = noise_pp_V_ > 0 ? noise_pp_V_ * (noise_.uniform() - 0.5) : 0.0;
    return physics::read_deflection(electronics_, t.deflection_m + t.thermal_deflection_m, noise).output_V + adc_noise;
  }
  return adc_noise;
}

double SimulatedDaq::convert(const DaqChannel& c, double volts) const noexcept {
  const DaqSubdeviceInfo& ai = info_.subdevices[kAnalogIn];
  const DaqRange& r = ai.ranges[std::size_t(c.range)];
  return code_to_volts(volts_to_code(volts, r, ai.maxdata), r, ai.maxdata);
}

bool SimulatedDaq::read_V(const DaqChannel* channels, std::size_t n, double* volts) noexcept {
  bool ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    const DaqChannel& c = channels[i];
    if (c.subdevice != kAnalogIn || c.channel < 0 || c.channel >= 16 || c.range < 0 || c.range >= 4) {
      volts[i] = std::numeric_limits<double>::quiet_NaN();
      ok = false;
      continue;
    }
    // Multiplexed: each conversion after the previous one.
    if (i > 0) {
      run(options_.conversion_time_s);
      consumed_s_ += options_.conversion_time_s;
    }
    volts[i] = convert(c, analog_input_V(c.channel));
  }
  return ok;
}

void SimulatedDaq::read_burst(const DaqChannel& c, double rate_hz, std::size_t n, double* volts) {
  const double max_rate = 1.0 / options_.conversion_time_s;
  if (!(rate_hz > 0) || rate_hz > max_rate * (1 + 1e-9))
    throw InputError("sim DAQ: one channel samples at most " + json::format_number(max_rate) + " Hz (" +
                     json::format_number(options_.conversion_time_s * 1e6) + " us per conversion), not " +
                     json::format_number(rate_hz) + " Hz");
  if (c.subdevice != kAnalogIn || c.channel < 0 || c.channel >= 16 || c.range < 0 || c.range >= 4)
    throw InputError("sim DAQ: burst from a channel the board does not have");
  const double dt = 1.0 / rate_hz;
  if (c.channel == kDeflection && !external_) {
    // The fast path: the stage held, the thermal mode sampled at the rate.
    std::vector<double> zeta(n);
    world_->deflection_burst_m(dt, n, zeta.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double noise = noise_pp_V_ > 0 ? noise_pp_V_ * (noise_.uniform() - 0.5) : 0.0;
      const double v = physics::read_deflection(electronics_, zeta[i], noise).output_V +
                       options_.adc_noise_V * noise_.fast_gaussian();
      volts[i] = convert(c, v);
    }
    run(dt * double(n));
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    volts[i] = convert(c, analog_input_V(c.channel));
    run(dt);
  }
}

void SimulatedDaq::run(double dt_s) noexcept {
  if (!(dt_s > 0)) return;
  if (external_)
    external_->advance(dt_s);
  else
    world_->advance(time_s_, dt_s);
  time_s_ += dt_s;
}

void SimulatedDaq::advance(double dt_s) noexcept {
  // The conversions of this tick have already moved the world on.
  const double rest = dt_s - consumed_s_;
  consumed_s_ = rest < 0 ? -rest : 0.0;
  run(rest);
}

}  // namespace telenano::haptics

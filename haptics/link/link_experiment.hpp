// One cell of the link table (docs/network.md "Measured"; telenano bench
// link): a thesis scenario run through the in-process link (linked_slave.hpp)
// with a scheme, a round trip and a loss, on the simulated clock, and what
// it did, against the same scenario run undelayed in one process (the
// single-process path, the table's reference):
//  - stable: no growing oscillation and the energy observers bounded;
//  - contact reached (and when), the steady-state ratios of the thesis'
//    ideal response (Eq. 5.11) on what the slave really did;
//  - rms force error against the undelayed run, the largest force felt
//    (impacts at contact), the largest slave force against its limit,
//    the drift of the slave from the master's command as it arrived (the
//    command one one-way delay earlier: a moving command's transport lag is
//    not drift).
#pragma once

#include <string>
#include <vector>

#include "haptics/link/link_types.hpp"
#include "haptics/link/slave_endpoint.hpp"
#include "haptics/session/scenarios.hpp"
#include "physics/params/params.hpp"

namespace telenano::link {

struct LinkCellOptions {
  Scheme scheme = Scheme::none;
  double rtt_s = 0;        // the round trip: each way rtt/2
  double jitter_s = 0;     // +- each way
  double loss = 0;         // per datagram, each way
  std::uint64_t seed = 1;
  SchemeParams scheme_params;  // scheme-specific values (scaling and scheme are set from the scenario)
};

// The undelayed reference of a scenario: its log and force trace.
struct LinkReference {
  std::vector<haptics::TeleopRecord> records;
};

struct LinkCellResult {
  std::string scenario, scheme;
  double rtt_s = 0, loss = 0;
  bool stable = false;
  bool growing_oscillation = false;
  double oscillation_N = 0;         // rms of the felt-scale slave force above 5 Hz, last third of the run [N]
  double master_energy_min_J = 0;   // the master's passivity observer (controller ports), its lowest value [J]
  double network_energy_min_J = 0;  // operator port + the real slave's port, lowest value [J]
  bool contact = false;
  double contact_time_s = 0;        // NaN: none
  double steady_force_ratio = 0, steady_position_ratio = 0;  // NaN: no steady stretch
  double rms_force_error_N = 0;     // alpha_f (F_s - F_s undelayed), rms over the run [N]
  double max_felt_N = 0;            // largest alpha_f F shown to the controller [N]
  double max_slave_force_N = 0, force_limit_N = 0;
  bool within_limit = false;
  double drift_m = 0;               // slave stage minus the master's command delayed by the one-way delay, mean of the last 10 % [m]
  double mean_rtt_s = 0;            // measured by the master
  std::uint64_t force_limit_ticks = 0, ticks = 0;
  std::uint32_t slave_faults = 0;
  double compute_per_tick_s = 0;    // wall time per tick of the whole run (both ends, simulated) [s]
};

// The reference run (the single-process path).
LinkReference run_reference(const haptics::ScenarioSetup& setup, const physics::Params& params);
// One cell. `reference` from run_reference of the same setup.
LinkCellResult run_link_cell(const haptics::ScenarioSetup& setup, const physics::Params& params,
                             const LinkCellOptions& options, const LinkReference& reference);
// The scheme parameters a scenario runs with by default (its scaling, the
// wave impedance for its master): the CLI's defaults too.
SchemeParams scenario_scheme_params(const haptics::ScenarioSetup& setup, Scheme scheme);
// The slave's safety settings of a scenario (its force limit).
SlaveSafetySettings scenario_slave_safety(const haptics::ScenarioSetup& setup);
// The local model of model-mediated teleoperation for a scenario (pointers into `params`, `surface`).
LocalModel scenario_local_model(const haptics::ScenarioSetup& setup, const physics::Params& params,
                                core::HeightMap& surface);

}  // namespace telenano::link

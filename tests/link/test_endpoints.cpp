// The two ends of a session without sockets: the slave's own safety (the
// force limit on what it measures, the retreat after a dead link, latched),
// the master's dead-link rule, and whole scenarios through the in-process
// link (linked_slave.hpp) against the single-process path they must equal
// when the link is perfect.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "haptics/link/link_experiment.hpp"
#include "haptics/link/linked_slave.hpp"
#include "haptics/link/master_endpoint.hpp"
#include "haptics/link/slave_endpoint.hpp"
#include "haptics/session/scenarios.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/params/params.hpp"

namespace tl = telenano::link;
namespace th = telenano::haptics;

namespace {

telenano::physics::Params scenario_params(const th::ScenarioSetup& setup) {
  telenano::physics::ParamOverrides o;
  if (!setup.preset_overrides.empty()) o = telenano::physics::parse_overrides(setup.preset_overrides);
  return telenano::physics::load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/" + setup.preset + ".json", o);
}

tl::Received master_datagram(double z_command_m, double t_s) {
  tl::Received r;
  r.header.type = tl::DatagramType::master_stream;
  r.header.t_send_s = t_s;
  r.master.z_command_m = z_command_m;
  return r;
}

// touch-si's slave end under a master asking for 3 um into the sample
// (0.6 um gap: 19 uN on k_c = 8 N/m) for 3 s, with the force limit given.
struct Pressed {
  double max_force_N = 0;  // the largest true force
  bool saturated = false;  // the deflection reading saturated at some tick
  std::uint32_t faults = 0;
};
Pressed press_3um_deep(double force_limit_N) {
  const th::ScenarioSetup setup = th::scenario_setup("touch-si");
  const auto params = scenario_params(setup);
  telenano::core::HeightMap surface;
  th::NanoSimulatorSlave sim(params, th::scenario_slave_options(setup, params, surface));
  tl::SchemeParams p;
  tl::SlaveSafetySettings safety;
  safety.force_limit_N = force_limit_N;
  tl::SlaveEndpoint e(sim, p, safety);
  e.begin(0);
  const double z0 = sim.read().z_m;
  tl::SlaveStream out;
  tl::DatagramHeader h;
  Pressed r;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 1e-3;
    e.receive(master_datagram(z0 + std::min(3e-6, 3e-6 * t), t), t);
    e.tick(t, 1e-3, out, h);
    r.max_force_N = std::max(r.max_force_N, sim.truth().force_N);
    r.saturated = r.saturated || sim.read().deflection_saturated;
  }
  r.faults = e.faults();
  return r;
}

}  // namespace

TEST(LinkSlaveEndpoint, ForceLimitHoldsOnTheMeasuredForceWhateverTheMasterCommands) {
  const Pressed r = press_3um_deep(1e-6);  // 1 uN, well inside the deflection range (2.64 uN)
  EXPECT_EQ(r.faults, 0u);
  // The predictive bound leaves the force at the limit (stage noise of the
  // closed-loop stage: 20 nm pp on 8 N/m is 0.16 uN; allow 10 %).
  EXPECT_LE(r.max_force_N, 1.1e-6);
  EXPECT_GT(r.max_force_N, 0.8e-6) << "it did press up to the limit";
}

TEST(LinkSlaveEndpoint, ALimitBeyondTheDeflectionRangeStopsAtTheRangeUnsaturated) {
  // Above the deflection range (10 V x 0.033 um/V x 8 N/m = 2.64 uN): a
  // saturated reading would hide how far past the range the force went, so
  // the slave stops short of it (by the reading's noise, 13 nN pp).
  const double range_N = 10 * 0.033e-6 * 8;
  const Pressed r = press_3um_deep(5e-6);
  EXPECT_FALSE(r.saturated);
  EXPECT_EQ(r.faults, 0u);
  EXPECT_LT(r.max_force_N, range_N);
  EXPECT_GT(r.max_force_N, range_N - 0.1e-6) << "it did press up to the range (3 um asked: 19 uN)";
}

TEST(LinkSlaveEndpoint, DeadLinkIsAFaultWithinThreeHeartbeatsAndTheSlaveRetreatsLatched) {
  const th::ScenarioSetup setup = th::scenario_setup("touch-si");
  const auto params = scenario_params(setup);
  telenano::core::HeightMap surface;
  th::NanoSimulatorSlave sim(params, th::scenario_slave_options(setup, params, surface));
  tl::SchemeParams p;
  tl::SlaveSafetySettings safety;
  safety.heartbeat_s = 0.05;
  tl::SlaveEndpoint e(sim, p, safety);
  e.begin(0);
  const double z0 = sim.read().z_m;
  tl::SlaveStream out;
  tl::DatagramHeader h;
  double t = 0;
  for (int i = 0; i < 500; ++i, t += 1e-3) {
    e.receive(master_datagram(z0 + 0.5e-6 * t / 0.5, t), t);
    e.tick(t, 1e-3, out, h);
  }
  const double z_at_loss = e.z_reference_m(), t_loss = t;
  // The master falls silent.
  double t_fault = -1;
  std::vector<double> z;
  for (int i = 0; i < 300; ++i, t += 1e-3) {
    e.tick(t, 1e-3, out, h);
    if (t_fault < 0 && e.faults()) t_fault = t;
    z.push_back(e.z_reference_m());
  }
  ASSERT_GT(t_fault, 0);
  EXPECT_TRUE(e.faults() & tl::kLinkFaultDead);
  EXPECT_LE(t_fault - t_loss, 3 * 0.05 + 2e-3) << "within 3 heartbeat periods (plus a tick)";
  // Hold first (retreat_hold_s), then away from the sample.
  const std::size_t fault_index = static_cast<std::size_t>(std::lround((t_fault - t_loss) / 1e-3));
  EXPECT_NEAR(z[fault_index + 10], z_at_loss, 1e-12) << "holding";
  EXPECT_LT(z.back(), z_at_loss - 0.5e-6) << "moved away (20 um/s for the last ~0.1 s)";
  // A master datagram now does not move it: latched until a new session.
  e.receive(master_datagram(z0 + 1e-6, t), t);
  e.tick(t, 1e-3, out, h);
  EXPECT_TRUE(out.flags & tl::kSlaveFlagRetreating);
  EXPECT_LT(e.z_reference_m(), z_at_loss);
  e.reset_faults();
  EXPECT_TRUE(e.faults() & tl::kLinkFaultDead) << "a dead link is not reset by a command, only by a new session";
  // A new session waits the set-up's timeout for the master's first
  // datagram (a round trip's share away), holding meanwhile.
  tl::SlaveEndpoint fresh(sim, p, safety);
  fresh.begin(t);
  const double z_start = fresh.z_reference_m();
  fresh.tick(t + 1.0, 1e-3, out, h);
  EXPECT_EQ(fresh.faults(), 0u) << "1 s without a first datagram is not dead yet";
  EXPECT_NEAR(fresh.z_reference_m(), z_start, 1e-12) << "holding";
  fresh.tick(t + tl::kFirstDatagramTimeout_s + 0.001, 1e-3, out, h);
  EXPECT_TRUE(fresh.faults() & tl::kLinkFaultDead);
}

TEST(LinkMasterEndpoint, RendersNonFiniteOnceTheSlaveIsSilentForThreeHeartbeats) {
  th::SlaveSpecs specs;
  specs.k_c_N_per_m = 8, specs.S_m_per_V = 33e-9;
  tl::SchemeParams p;
  tl::MasterEndpoint m(p, specs, nullptr, 0.05, 3);
  tl::SlaveStream first;
  first.z_m = 1e-6, first.force_N = 1e-8;
  m.begin(first, 0);
  tl::MasterStream out;
  tl::DatagramHeader h;
  // Before the slave's first datagram (a round trip and the slave's start
  // away) the set-up's timeout applies: silent for 1 s is not dead yet.
  m.step(1.0, 1e-3, 1e-6, nullptr, out, h);
  EXPECT_TRUE(std::isfinite(m.rendered().force_N));
  EXPECT_FALSE(m.dead());
  m.step(tl::kFirstDatagramTimeout_s + 0.001, 1e-3, 1e-6, nullptr, out, h);
  EXPECT_TRUE(m.dead()) << "no first datagram within the set-up's timeout";
  // Once the link is up, 3 heartbeats of silence are dead.
  m.begin(first, 0);
  tl::Received r;
  r.header.type = tl::DatagramType::slave_stream;
  r.slave = first;
  m.receive(r, 0);
  m.step(0.149, 1e-3, 1e-6, nullptr, out, h);
  EXPECT_TRUE(std::isfinite(m.rendered().force_N));
  m.step(0.151, 1e-3, 1e-6, nullptr, out, h);
  EXPECT_FALSE(std::isfinite(m.rendered().force_N)) << "the teleoperator latches non_finite: force zero, stage held";
  EXPECT_TRUE(m.dead());
}

TEST(LinkedSlave, PerfectLinkWithNoneReproducesTheSingleProcessRun) {
  const th::ScenarioSetup setup = th::scenario_setup("touch-si");
  const auto params = scenario_params(setup);
  const tl::LinkReference reference = tl::run_reference(setup, params);
  tl::LinkCellOptions o;
  o.scheme = tl::Scheme::none;
  o.scheme_params = tl::scenario_scheme_params(setup, o.scheme);
  const tl::LinkCellResult r = tl::run_link_cell(setup, params, o, reference);
  const th::ScenarioSummary s = th::summarize(reference.records, setup.scaling);
  ASSERT_TRUE(r.contact);
  // One tick of transport each way (the slave reads the command in the
  // master's tick, the master the slave's state in the next): the contact
  // within 2 ms, the steady ratios within 0.5 % of the single-process run.
  EXPECT_NEAR(r.contact_time_s, s.contact_time_s, 2.5e-3);
  EXPECT_NEAR(r.steady_force_ratio, s.steady_force_ratio, 0.005 * s.steady_force_ratio);
  EXPECT_NEAR(r.steady_position_ratio, s.steady_position_ratio, 0.005 * s.steady_position_ratio);
  EXPECT_TRUE(r.stable);
  EXPECT_TRUE(r.within_limit);
}

// The drift column measures the slave against the command as it reached
// it (one one-way delay earlier), not the transport lag of a moving
// command: on touch-si the command still moves in the last 10 % (the
// release), where v D alone was 47 nm at 10 ms and ~920 nm at 200 ms.
// What remains is the stage's own tracking of that moving command, the
// same at any delay: none at 10 ms and model-mediated at 200 ms (both keep
// the operator's loop as undelayed) within 5 nm of the undelayed cell's
// 38 nm (0.0 and 0.4 nm measured).
TEST(LinkedSlave, DriftIsMeasuredAgainstTheDelayedCommand) {
  const th::ScenarioSetup setup = th::scenario_setup("touch-si");
  const auto params = scenario_params(setup);
  const tl::LinkReference reference = tl::run_reference(setup, params);
  auto drift = [&](tl::Scheme scheme, double rtt_s) {
    tl::LinkCellOptions o;
    o.scheme = scheme;
    o.rtt_s = rtt_s;
    o.scheme_params = tl::scenario_scheme_params(setup, scheme);
    return tl::run_link_cell(setup, params, o, reference).drift_m;
  };
  const double undelayed = drift(tl::Scheme::none, 0);
  EXPECT_GT(undelayed, 10e-9) << "the release still moves the command in the last 10 %";
  EXPECT_NEAR(drift(tl::Scheme::none, 0.010), undelayed, 5e-9);
  EXPECT_NEAR(drift(tl::Scheme::model_mediated, 0.200), undelayed, 5e-9);
}

TEST(LinkedSlave, EverySchemeKeepsTheTipSafeAt200MsAnd10PercentLoss) {
  for (const char* name : {"touch-si", "touch-mica"}) {
    const th::ScenarioSetup setup = th::scenario_setup(name);
    const auto params = scenario_params(setup);
    const tl::LinkReference reference = tl::run_reference(setup, params);
    for (tl::Scheme scheme : {tl::Scheme::none, tl::Scheme::wave, tl::Scheme::tdpa, tl::Scheme::model_mediated}) {
      tl::LinkCellOptions o;
      o.scheme = scheme;
      o.rtt_s = 0.2;
      o.loss = 0.1;
      o.scheme_params = tl::scenario_scheme_params(setup, scheme);
      const tl::LinkCellResult r = tl::run_link_cell(setup, params, o, reference);
      SCOPED_TRACE(std::string(name) + " " + tl::scheme_name(scheme));
      EXPECT_TRUE(r.within_limit) << r.max_slave_force_N << " N against " << r.force_limit_N;
      EXPECT_NEAR(r.mean_rtt_s, 0.2, 0.003) << "the emulator's round trip, as the master measures it";
      if (scheme != tl::Scheme::none) {
        EXPECT_TRUE(r.stable) << "a passive or local scheme";
      }
      EXPECT_EQ(r.slave_faults & tl::kLinkFaultDead, 0u) << "10 % loss never silences the link for 3 heartbeats";
    }
  }
}

// Model-mediated on the undelayed link (issue 16's table): on touch-mica the
// slave is held in adhesive contact and never fits a contact line, and the
// master used to align the slave's snap-in (9.18 nm) with its model's line
// (10.49 nm): the model sat 1.3 nm deeper than the slave, +9.5 nN rendered
// against -10 nN measured, a steady force ratio of -0.97 on what the slave
// really did. Now the surface moves on fitted lines only: the ratio has the
// baseline's sign and lies within 0.15 of it (measured 1.136 against none's
// 1.050: the model's sweep fits its line over 0-10 nN, the slave's around
// its hold), and the rms force error against the undelayed run is below a
// half of what it was (1.42 N -> 0.52 N on the finger's scale).
TEST(LinkedSlave, ModelMediatedUndelayedFollowsTheSlavesForceOnTouchMica) {
  const th::ScenarioSetup setup = th::scenario_setup("touch-mica");
  const auto params = scenario_params(setup);
  const tl::LinkReference reference = tl::run_reference(setup, params);
  auto cell = [&](tl::Scheme scheme) {
    tl::LinkCellOptions o;
    o.scheme = scheme;
    o.scheme_params = tl::scenario_scheme_params(setup, scheme);
    return tl::run_link_cell(setup, params, o, reference);
  };
  const tl::LinkCellResult none = cell(tl::Scheme::none), mm = cell(tl::Scheme::model_mediated);
  ASSERT_TRUE(std::isfinite(mm.steady_force_ratio));
  EXPECT_NEAR(mm.steady_force_ratio, none.steady_force_ratio, 0.15);
  EXPECT_LT(mm.rms_force_error_N, 0.7);
  EXPECT_TRUE(mm.stable);
  EXPECT_TRUE(mm.within_limit);
}

// The link emulator and the schemes' halves on their own: the emulator
// delays by exactly D without jitter, loses a fraction P (binomial bounds),
// reproduces with its seed and stays bounded; the wave transforms keep the
// power identity and the reconstruction never spends more wave energy than
// arrived; TDPA's slave never gives out more energy than the master put in;
// the estimator finds a contact line and a pull-off it is shown.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "haptics/link/environment_estimator.hpp"
#include "haptics/link/link_emulator.hpp"
#include "haptics/link/tdpa.hpp"
#include "haptics/link/wave.hpp"
#include "physics/core/error.hpp"
#include "physics/core/seeded_random.hpp"

namespace tl = telenano::link;

TEST(LinkEmulator, DelaysByExactlyDWithoutJitterAndKeepsOrder) {
  tl::EmulatorConfig c;
  c.delay_s = 0.1;
  tl::LinkEmulator e(c, 0);
  std::uint8_t in[8] = {}, out[tl::kMaxDatagramBytes];
  std::size_t n = 0;
  for (int i = 0; i < 10; ++i) {
    in[0] = static_cast<std::uint8_t>(i);
    ASSERT_TRUE(e.submit(i * 1e-3, in, 8));
  }
  EXPECT_FALSE(e.deliver(0.0999, out, n)) << "nothing before D";
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(e.deliver(0.1 + i * 1e-3 - 1e-6, out, n)) << i;
    ASSERT_TRUE(e.deliver(0.1 + i * 1e-3, out, n)) << i;
    EXPECT_EQ(out[0], i);
    EXPECT_EQ(n, 8u);
  }
  EXPECT_EQ(e.pending(), 0u);
}

TEST(LinkEmulator, LosesTheFractionPAndReproducesWithItsSeed) {
  tl::EmulatorConfig c;
  c.loss = 0.1, c.delay_s = 0.005, c.jitter_s = 0.004, c.seed = 42;
  tl::LinkEmulator a(c, 0), b(c, 0), other_direction(c, 1);
  std::uint8_t d[4] = {}, out[tl::kMaxDatagramBytes];
  std::size_t n = 0;
  const int N = 100000;
  std::vector<double> due_a, due_b;
  int lost_a = 0, lost_other = 0, same = 0;
  for (int i = 0; i < N; ++i) {
    std::memcpy(d, &i, 4);
    const bool ka = a.submit(i * 1e-3, d, 4), kb = b.submit(i * 1e-3, d, 4);
    const bool ko = other_direction.submit(i * 1e-3, d, 4);
    lost_a += !ka, lost_other += !ko;
    same += ka == kb;
    while (a.deliver(i * 1e-3, out, n)) due_a.push_back(i * 1e-3 + 1e3 * out[0]);
    while (b.deliver(i * 1e-3, out, n)) due_b.push_back(i * 1e-3 + 1e3 * out[0]);
    while (other_direction.deliver(i * 1e-3, out, n)) {
    }
  }
  EXPECT_EQ(a.overflowed() + other_direction.overflowed(), 0u) << "drained every tick: never full";
  // Binomial(1e5, 0.1): sd = 95; 5 sd either side.
  EXPECT_NEAR(lost_a, 10000, 475);
  EXPECT_NEAR(lost_other, 10000, 475);
  EXPECT_EQ(same, N) << "same seed, same losses";
  EXPECT_EQ(due_a, due_b) << "same seed, same deliveries";
  EXPECT_NE(lost_a, lost_other) << "the two directions draw their own numbers";
}

TEST(LinkEmulator, JitterStaysWithinDPlusMinusJAndStoreIsBounded) {
  tl::EmulatorConfig c;
  c.delay_s = 0.05, c.jitter_s = 0.02, c.seed = 3;
  tl::LinkEmulator e(c, 0);
  std::uint8_t d[8] = {}, out[tl::kMaxDatagramBytes];
  std::size_t n = 0;
  double min_delay = 1, max_delay = 0;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 1e-3;
    std::memcpy(d, &t, 8);
    e.submit(t, d, 8);
    for (double now = t; e.deliver(now, out, n);) {
      double sent;
      std::memcpy(&sent, out, 8);
      min_delay = std::min(min_delay, now - sent);
      max_delay = std::max(max_delay, now - sent);
    }
  }
  // Delivered at the first tick at or after its due time: within a tick of [D - J, D + J].
  EXPECT_GE(min_delay, 0.03 - 1e-9);
  EXPECT_LE(max_delay, 0.07 + 1e-3 + 1e-9);
  tl::EmulatorConfig slow;
  slow.delay_s = 2.0;
  tl::LinkEmulator full(slow, 0);
  int accepted = 0;
  for (int i = 0; i < 5000; ++i) accepted += full.submit(0, d, 8);
  EXPECT_EQ(accepted, int(tl::LinkEmulator::kCapacity));
  EXPECT_EQ(full.overflowed(), 5000u - tl::LinkEmulator::kCapacity);
  EXPECT_THROW(tl::LinkEmulator(tl::EmulatorConfig{0.01, 0.02, 0, 1}, 0), telenano::InputError) << "J > D";
  EXPECT_THROW(tl::LinkEmulator(tl::EmulatorConfig{0.01, 0, 1.0, 1}, 0), telenano::InputError) << "P = 1";
}

TEST(LinkWave, ReconstructionFollowsTheIntegralButNeverSpendsEnergyNotReceived) {
  tl::WaveReconstruction r;
  telenano::core::SeededRandom rng(5);
  const double dt = 1e-3;
  double U = 0, E = 0, spent = 0;
  for (int i = 0; i < 5000; ++i) {
    const double u = std::sin(i * 0.01) + 0.3 * rng.uniform(-1, 1);
    U += u * dt, E += u * u * dt;
    if (rng.uniform() > 0.3) r.receive(U, E);  // 30 % of the updates lost
    const double w = r.next(dt);
    spent += w * w * dt;
    ASSERT_LE(spent, E * (1 + 1e-12) + 1e-15) << "tick " << i;
  }
  // What the energy bound held back is caught up only with energy from
  // elsewhere (the slave's reservoir, its matching damper's dissipation):
  // given enough, the integral is passed on whole, and exactly the extra
  // energy is drawn from the reservoir.
  r.receive(U, E);
  const double before_J = r.energy_used_J(), lag = r.withheld();
  double reservoir_J = 10.0;
  r.next(dt, &reservoir_J);
  EXPECT_NEAR(r.withheld(), 0.0, 1e-12) << "lag was " << lag;
  const double drawn_J = 10.0 - reservoir_J, spent_J = r.energy_used_J() - before_J;
  EXPECT_NEAR(spent_J, lag * lag / dt, 1e-9 * spent_J) << "one tick: w = lag / dt";
  EXPECT_NEAR(drawn_J, spent_J - std::max(0.0, E - before_J), 1e-9 * spent_J) << "only what the budget lacked";
}

TEST(LinkWave, PortsKeepThePowerIdentityAndAMatchedSlaveReflectsNothingInFreeSpace) {
  tl::SchemeParams p;
  p.scheme = tl::Scheme::wave;
  p.wave_impedance_N_s_per_m = 2.0;  // alpha = 1: b = 2 N s/m in slave units
  telenano::haptics::SlaveSpecs specs;
  specs.k_c_N_per_m = 1, specs.S_m_per_V = 1;
  tl::WaveMaster master(p, specs);
  tl::WaveSlave slave(p);
  telenano::haptics::SlaveSample at;
  slave.begin(at);
  tl::MasterStream m;
  tl::SlaveStream s;
  // Free space (F_e = 0): the slave sends no wave back, and moves as the master.
  // The master's first command is where the slave starts (z = 0): from
  // there on the slave moves as the master.
  double z = 0;
  for (int i = 0; i < 200; ++i, z += 1e-3 * 1e-3) {  // 1 mm/s
    master.step(z, 1e-3, m);
    slave.receive(m);
    s = tl::SlaveStream{};
    const double z_s = slave.step(at, 1e-3, s);
    EXPECT_EQ(s.wave_E_J, 0.0);
    if (i > 2) {
      EXPECT_NEAR(z_s, z, 1e-12);
    }
    master.receive(s);
  }
  // The felt force in free motion is the wave impedance's damping, b x'.
  EXPECT_NEAR(master.rendered().force_N, 2.0 * 1e-3, 1e-9);
  // At rest pressing on F_e, the master feels exactly F_e.
  at.force_N = 0.5;
  for (int i = 0; i < 400; ++i) {
    master.step(z, 1e-3, m);
    slave.receive(m);
    s = tl::SlaveStream{};
    slave.step(at, 1e-3, s);
    master.receive(s);
  }
  EXPECT_NEAR(master.rendered().force_N, 0.5, 1e-6);
}

TEST(LinkTdpa, SlaveNeverGivesOutMoreEnergyThanTheMasterPutInDelayed) {
  telenano::haptics::SlaveSpecs specs;
  tl::TdpaMaster master(specs);
  tl::TdpaSlave slave;
  telenano::haptics::SlaveSample s;
  slave.begin(s);
  // A spring environment behind a 50-tick delay, the master pushing in and out.
  const int delay = 50;
  std::vector<tl::MasterStream> forward;
  std::vector<tl::SlaveStream> backward;
  double z_ref = 0;
  for (int i = 0; i < 4000; ++i) {
    const double z_cmd = 1e-6 * (1 - std::cos(i * 0.005));
    tl::MasterStream m;
    master.step(z_cmd, 1e-3, m);
    forward.push_back(m);
    if (i >= delay) slave.receive(forward[i - delay]);
    s.force_N = 10.0 * std::max(0.0, z_ref - 0.5e-6);  // 10 N/m spring beyond 0.5 um
    tl::SlaveStream out;
    z_ref = slave.step(s, 1e-3, out);
    backward.push_back(out);
    backward.back().force_N = s.force_N;
    if (i >= delay) master.receive(backward[i - delay]);
    const double master_in_delayed = i >= delay ? forward[i - delay].energy_in_J : 0.0;
    // The observer books a move at the force after it, the controller
    // allowed it at the force before: on the 10 N/m spring they differ by
    // k dz^2 for one move, dz <= 5 nm per tick (1e-6 * 0.005 m/tick), and
    // the excess never accumulates (each budget is what the observer booked).
    ASSERT_LE(slave.energy_out_J(), master_in_delayed + 10.0 * 5e-9 * 5e-9) << "tick " << i;
    const double slave_in_delayed = i >= delay ? backward[i - delay].energy_in_J : 0.0;
    // The master's controller acts one tick late: allow one tick's worth.
    ASSERT_LE(master.energy_out_J(), slave_in_delayed + 1e-3 * 10.0 * 1e-6 * 1e-6 * 1.0 + 1e-15) << "tick " << i;
  }
  EXPECT_GT(master.energy_in_J(), 0.0) << "the spring was pressed";
}

TEST(LinkEstimator, FindsTheContactLineAndThePullOff) {
  tl::EstimatorConfig c;
  c.contact_force_N = 10e-9, c.jump_force_N = 15e-9, c.min_spread_m = 20e-9;
  tl::EnvironmentEstimator e(c);
  telenano::core::SeededRandom rng(9);
  const double k = 8, zc = 50.6e-6, pull_off = 30e-9;
  bool contact = false;
  auto force = [&](double z) {
    if (z >= zc) contact = true;
    if (contact && k * (z - zc) < -pull_off) contact = false;
    return contact ? k * (z - zc) : 0.0;
  };
  double z = 50.3e-6;
  for (int i = 0; i < 3000; ++i, z += 0.2e-9) e.update(z, force(z) + rng.uniform(-6.5e-9, 6.5e-9), 1e-3);
  ASSERT_TRUE(e.estimate().stiffness_valid);
  EXPECT_NEAR(e.estimate().stiffness_N_per_m, k, 0.1 * k) << "noise 13 nN pp over 120 nm of contact";
  EXPECT_NEAR(e.estimate().surface_z_m, zc, 5e-9);
  for (int i = 0; i < 3000 && !e.estimate().adhesion_valid; ++i, z -= 0.2e-9)
    e.update(z, force(z) + rng.uniform(-6.5e-9, 6.5e-9), 1e-3);
  ASSERT_TRUE(e.estimate().adhesion_valid);
  EXPECT_NEAR(e.estimate().adhesion_N, pull_off, 8e-9) << "the most negative force before the jump, noise included";
}

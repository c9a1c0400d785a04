// The DAQ rig (haptics/slaves/daq_rig_slave.hpp) on the simulated board
// (simulated_daq.hpp): the board's conversions, the rig file checked
// against the board, the slave's own safety, every fault with its retreat.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "haptics/slaves/daq_rig_slave.hpp"
#include "haptics/slaves/procedures.hpp"
#include "haptics/slaves/simulated_daq.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"

namespace telenano::haptics {
namespace {

const std::string kRig = std::string(TELENANO_SOURCE_DIR) + "/assets/rigs/thesis-daq-sim.json";

physics::Params params() { return physics::load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/thesis-6.7.1.json"); }
RigConfig rig() { return rig_from_json(json::parse_file(kRig), kRig); }

std::unique_ptr<SimulatedDaq> board(double gap_m = 2e-6) {
  SimulatedDaqOptions o;
  o.world.initial_gap_m = gap_m;
  return std::make_unique<SimulatedDaq>(params(), o);
}

// A board that goes wrong after `good` reads: fails, reads NaN, or pins
// every input at the top of its range.
class FaultyDaq final : public Daq {
 public:
  enum class Mode { fail, nan, rail };
  FaultyDaq(std::unique_ptr<SimulatedDaq> inner, Mode mode, int good) : inner_(std::move(inner)), mode_(mode), good_(good) {}
  const DaqBoardInfo& info() const override { return inner_->info(); }
  bool write_V(const DaqChannel& c, double v) noexcept override { return inner_->write_V(c, v); }
  bool read_V(const DaqChannel* c, std::size_t n, double* v) noexcept override {
    const bool ok = inner_->read_V(c, n, v);
    if (reads_++ < good_) return ok;
    for (std::size_t i = 0; i < n; ++i) v[i] = mode_ == Mode::nan ? NAN : mode_ == Mode::rail ? 10.0 : NAN;
    return mode_ != Mode::fail;
  }
  void read_burst(const DaqChannel& c, double r, std::size_t n, double* v) override { inner_->read_burst(c, r, n, v); }
  void advance(double dt) noexcept override { inner_->advance(dt); }
  const SimulatedDaq& inner() const { return *inner_; }

 private:
  std::unique_ptr<SimulatedDaq> inner_;
  Mode mode_;
  int good_, reads_ = 0;
};

TEST(SimulatedDaq, DAValuesAre16BitCodesOfTheRange) {
  auto b = board();
  const DaqChannel z{SimulatedDaq::kAnalogOut, 2, 0};
  ASSERT_TRUE(b->write_V(z, 1.23456));
  const double lsb = 20.0 / 65535;  // +-10 V on 16 bits
  EXPECT_NEAR(b->written_V(2), 1.23456, 0.5 * lsb + 1e-12);
  const double codes = (b->written_V(2) + 10.0) / lsb;  // a whole number of codes above -10 V
  EXPECT_NEAR(codes, std::round(codes), 1e-6);
  ASSERT_TRUE(b->write_V(z, 25.0));  // clipped at the range
  EXPECT_DOUBLE_EQ(b->written_V(2), 10.0);
  EXPECT_FALSE(b->write_V({SimulatedDaq::kAnalogOut, 4, 0}, 1.0));  // no such channel
}

TEST(SimulatedDaq, AnInputBeyondItsRangeReadsTheRail) {
  auto b = board();
  // The z LVDT at mid-travel is 5 V: the +-1 V range (index 3) clips it.
  const DaqChannel narrow{SimulatedDaq::kAnalogIn, 2, 3};
  double v = 0;
  ASSERT_TRUE(b->read_V(&narrow, 1, &v));
  EXPECT_DOUBLE_EQ(v, 1.0);
  const DaqChannel wide{SimulatedDaq::kAnalogIn, 2, 0};
  ASSERT_TRUE(b->read_V(&wide, 1, &v));
  EXPECT_NEAR(v, 5.0, 0.01);  // 50 um at 10 um/V, within the LVDT's noise
}

TEST(SimulatedDaq, ConversionsTakeTenMicrosecondsEach) {
  auto b = board();
  DaqChannel c[4] = {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0, 3, 0}};
  double v[4];
  b->read_V(c, 4, v);
  EXPECT_NEAR(b->time_s(), 30e-6, 1e-12);  // the 2nd..4th conversions moved the world on
  b->advance(1e-3);
  EXPECT_NEAR(b->time_s(), 1e-3, 1e-12);   // the tick's rest, not a full extra millisecond
  EXPECT_THROW(b->read_burst(c[3], 200e3, 16, v), InputError);  // faster than one conversion
}

TEST(DaqRig, AWrongChannelOrRangeIsOneLineNamingTheKey) {
  auto b = board();
  RigConfig r = rig();
  r.axes[2].reference.channel = 7;
  try {
    check_rig_channels(r, b->info());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), (kRig + ": key 'z_reference_channel' = 7: subdevice 1 of sim (simulated 16-bit DAQ "
                                   "(thesis rig)) (analog output) has no channel 7 (it has 0..3)")
                               .c_str());
  }
  r = rig();
  for (auto& a : r.axes) a.reference.range = 2;
  try {
    check_rig_channels(r, b->info());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'ao_range' = 2: subdevice 1 of sim"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has no range 2 (its ranges: 0: [-10, 10] V)"), std::string::npos) << e.what();
  }
  r = rig();
  for (auto& a : r.axes) a.sensor.subdevice = 1;
  r.deflection.subdevice = 1;
  EXPECT_THROW(check_rig_channels(r, b->info()), InputError);
}

TEST(DaqRig, OpeningMovesNothing) {
  auto b = board();
  const double z0 = b->world().stage_position_m();
  DaqRigSlave slave(rig(), std::move(b));
  for (int i = 0; i < 200; ++i) slave.advance(i * 1e-3, 1e-3);
  const auto& sim = dynamic_cast<const SimulatedDaq&>(slave.daq());
  // Within the D/A's code (3 nm) and the loop's noise-driven wander.
  EXPECT_NEAR(sim.world().stage_position_m(), z0, 20e-9);
  EXPECT_NEAR(slave.read().z_m, z0, 30e-9);  // the LVDT reading: 20 nm p-p noise, 10 nm steps
}

TEST(DaqRig, ReferencesAreSlewLimitedAndStopAtTheSoftLimit) {
  RigConfig r = rig();
  DaqRigSlave slave(r, board());
  const auto& sim = dynamic_cast<const SimulatedDaq&>(slave.daq());
  const double z0 = sim.written_V(2) * SimulatedDaq::kStage_m_per_V;
  slave.advance(0, 1e-3);
  slave.command_z(z0 + 1e-6);
  // One 1 ms tick at 50 um/s: 50 nm (the D/A's 3 nm code aside).
  EXPECT_NEAR(sim.written_V(2) * SimulatedDaq::kStage_m_per_V - z0, 50e-9, 3.1e-9);
  slave.set_soft_limit(z0 + 0.2e-6);
  for (int i = 0; i < 100; ++i) {
    slave.command_z(z0 + 1e-6);
    slave.advance(i * 1e-3, 1e-3);
  }
  EXPECT_NEAR(sim.written_V(2) * SimulatedDaq::kStage_m_per_V, z0 + 0.2e-6, 3.1e-9);
}

TEST(DaqRig, TheApproachFindsTheSurfaceAndSetsTheSoftLimit) {
  RigConfig r = rig();
  DaqRigSlave slave(r, board(2e-6));
  ProcedureClock clock(slave);
  const ApproachResult a = approach_surface(slave, clock, r.approach, r.limits, 0.6e-6);
  // The surface is 2 um from the start; contact shows once the deflection
  // passes 0.25 V (8 nm of pressing) plus the stage's lag at 1 um/s (~5 nm).
  EXPECT_NEAR(a.contact_z_m - 50e-6, 2e-6, 40e-9);
  EXPECT_DOUBLE_EQ(a.soft_limit_z_m, a.contact_z_m + r.limits.beyond_contact_m);
  EXPECT_NEAR(a.final_z_m, a.contact_z_m - 0.6e-6, 30e-9);
  EXPECT_DOUBLE_EQ(slave.status().soft_limit_z_m, a.soft_limit_z_m);
  // No surface within the travel allowed.
  RigConfig far = r;
  far.approach.max_travel_m = 0.5e-6;
  DaqRigSlave other(far, board(2e-6));
  ProcedureClock c2(other);
  EXPECT_THROW(approach_surface(other, c2, far.approach, far.limits, 0.6e-6), InputError);
}

// Each fault: latched, reported in every sample, z held then ramped away by
// the retreat distance at the retreat speed.
void expect_retreat(FaultyDaq::Mode mode, std::uint32_t bit) {
  RigConfig r = rig();
  auto faulty = std::make_unique<FaultyDaq>(board(), mode, 50);
  const FaultyDaq* f = faulty.get();
  DaqRigSlave slave(r, std::move(faulty));
  double t = 0;
  double last_safe = 0;
  for (int i = 0; i < 100; ++i, t += 1e-3) {
    const SlaveSample s = slave.read();
    slave.command_z(s.z_m);
    if (!s.fault) last_safe = f->inner().written_V(2) * SimulatedDaq::kStage_m_per_V;  // what it sent last
    slave.advance(t, 1e-3);
  }
  EXPECT_TRUE(slave.read().fault);
  EXPECT_TRUE(slave.status().faults & bit) << slave.status().faults;
  EXPECT_FALSE(slave.status().fault_message.empty());
  // 2 um at 20 um/s: 100 ms; after 200 ms more it has arrived and holds.
  for (int i = 0; i < 200; ++i, t += 1e-3) {
    slave.read();
    slave.command_z(last_safe + 1e-6);  // ignored: the retreat owns z
    slave.advance(t, 1e-3);
  }
  EXPECT_TRUE(slave.status().retreated);
  EXPECT_NEAR(f->inner().written_V(2) * SimulatedDaq::kStage_m_per_V, last_safe - r.limits.retreat_distance_m, 5e-9);
}

TEST(DaqRig, AFailedReadRetreats) { expect_retreat(FaultyDaq::Mode::fail, kSlaveFaultDevice); }
TEST(DaqRig, ANaNReadingRetreats) { expect_retreat(FaultyDaq::Mode::nan, kSlaveFaultNonFinite); }
TEST(DaqRig, AnInputAtItsRailRetreats) { expect_retreat(FaultyDaq::Mode::rail, kSlaveFaultSaturation); }

TEST(DaqRig, TheLoopsRetreatRampsZAway) {
  DaqRigSlave slave(rig(), board());
  const auto& sim = dynamic_cast<const SimulatedDaq&>(slave.daq());
  const double z0 = sim.written_V(2) * SimulatedDaq::kStage_m_per_V;
  slave.retreat();
  EXPECT_TRUE(slave.status().faults & kSlaveFaultLoop);
  slave.advance(0, 1e-3);
  // At 20 um/s: 20 nm a tick, away from the sample.
  EXPECT_NEAR(sim.written_V(2) * SimulatedDaq::kStage_m_per_V, z0 - 20e-9, 3.1e-9);
}

TEST(DaqRig, CloseLeavesZRetracted) {
  auto b = board();
  SimulatedDaq* sim = b.get();
  DaqRigSlave slave(rig(), std::move(b));
  const double z0 = sim->written_V(2) * SimulatedDaq::kStage_m_per_V;
  slave.close();
  EXPECT_NEAR(sim->written_V(2) * SimulatedDaq::kStage_m_per_V, z0 - 2e-6, 3.1e-9);
  EXPECT_NEAR(sim->world().stage_position_m(), z0 - 2e-6, 0.2e-6);  // the stage on its way
}

// A board whose D/A writes are also copied to a place that outlives it, so
// that what the slave's destructor wrote can be read after the slave is gone.
class WatchedDaq final : public Daq {
 public:
  WatchedDaq(std::unique_ptr<SimulatedDaq> inner, std::vector<double>& written) : inner_(std::move(inner)), written_(written) {}
  const DaqBoardInfo& info() const override { return inner_->info(); }
  bool write_V(const DaqChannel& c, double v) noexcept override {
    const bool ok = inner_->write_V(c, v);
    if (c.channel >= 0 && static_cast<std::size_t>(c.channel) < written_.size()) written_[c.channel] = inner_->written_V(c.channel);
    return ok;
  }
  bool read_V(const DaqChannel* c, std::size_t n, double* v) noexcept override { return inner_->read_V(c, n, v); }
  void read_burst(const DaqChannel& c, double r, std::size_t n, double* v) override { inner_->read_burst(c, r, n, v); }
  void advance(double dt) noexcept override { inner_->advance(dt); }

 private:
  std::unique_ptr<SimulatedDaq> inner_;
  std::vector<double>& written_;
};

// Exit by an exception: the stack unwinds through the slave's destructor,
// which leaves z retracted by the retreat distance (2 um) from where it was.
TEST(DaqRig, AnExceptionUnwindsToARetractedZ) {
  std::vector<double> written(4, NAN);
  double z0 = NAN;
  try {
    auto b = board();
    const SimulatedDaq* sim = b.get();  // alive as long as the slave
    DaqRigSlave slave(rig(), std::make_unique<WatchedDaq>(std::move(b), written));
    for (int i = 0; i < 20; ++i) slave.advance(i * 1e-3, 1e-3);
    z0 = sim->written_V(2) * SimulatedDaq::kStage_m_per_V;
    throw std::runtime_error("a failure mid-run");
  } catch (const std::runtime_error&) {
  }
  // One D/A code of the 20 V / 65536 range is 3.05 nm of stage at 10 um/V.
  EXPECT_NEAR(written[2] * SimulatedDaq::kStage_m_per_V, z0 - 2e-6, 3.1e-9);
}

TEST(DaqRig, DryRunLogsTheWritesAndMovesNothing) {
  std::ostringstream log;
  std::unique_ptr<SimulatedDaq> b = board();
  const SimulatedDaq* sim = b.get();
  double z_written = 0;
  {
    DryRunLog dry(log);
    DaqRigOptions o;
    o.dry_run = &dry;
    DaqRigSlave slave(rig(), std::move(b), o);
    z_written = sim->written_V(2);
    for (int i = 0; i < 10; ++i) {
      slave.command_z(slave.read().z_m + 1e-6);
      slave.advance(i * 1e-3, 1e-3);
    }
    EXPECT_DOUBLE_EQ(sim->written_V(2), z_written);  // the board never saw a write
    slave.close();
  }
  const std::string text = log.str();
  EXPECT_EQ(text.rfind("t_s,target,value,unit\n", 0), 0u);
  EXPECT_NE(text.find(",ao1.2,"), std::string::npos);  // z reference on D/A 1.2
  EXPECT_NE(text.find(",ao1.3,"), std::string::npos);  // V_off on D/A 1.3
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 20);
}

TEST(DaqRig, Eq32WithVoffInSoftwareWhenThereIsNoOffsetChannel) {
  // Without the offset channel, V_off is added in software: V + G2 V_off.
  RigConfig r = rig();
  r.has_offset_channel = false;
  r.offset.channel = -1;
  DaqRigSlave a(r, board());
  r.bridge.offset_V = 0.01;  // 1 V after G2 = 100
  DaqRigSlave b(r, board());
  const double va = a.read().deflection_V;
  const SlaveSample sb = b.read();
  EXPECT_NEAR(sb.deflection_V - va, 1.0, 0.06);  // within the deflection noise (50 mV p-p) and a code
  EXPECT_NEAR(sb.force_N, r.k_c_N_per_m * r.bridge.sensitivity_m_per_V * sb.deflection_V, 1e-15);
}

}  // namespace
}  // namespace telenano::haptics

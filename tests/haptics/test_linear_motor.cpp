// The linear-motor master model (Sec. 4.2, Table 4.1, Eq. 4.4, 4.5, 5.7).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "haptics/devices/linear_motor.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {
struct ConstantHand final : Operator {
  double F;
  explicit ConstantHand(double f) : F(f) {}
  double force_N(double, double, double) noexcept override { return F; }
};
}  // namespace

// a^2 = G K_m K_p / T_m = 1e4 * 29.41 * 2.79e-5 / 1.1e-3 = 7459.4 s^-2, b = 909.1 s^-1:
// zeta = b / (2a) = 5.26 (heavily overdamped, ERRATA), and the -3 dB point of
// a^2/(s^2 + b s + a^2) is 8.28 rad/s = 1.318 Hz, not Table 4.1's "~30 Hz".
TEST(LinearMotor, ClosedLoopBandwidthFromTable41) {
  const PositionLoop loop = position_loop(LinearMotorParams{});
  EXPECT_NEAR(loop.a2_per_s2, 7459.445, 1e-3);
  EXPECT_NEAR(loop.b_per_s, 909.0909, 1e-3);
  EXPECT_NEAR(loop.damping_ratio(), 5.2629, 1e-3);
  EXPECT_NEAR(loop.bandwidth_Hz(), 1.3178, 1e-4);
  // |M(j w_bw)| = 1/sqrt(2) by construction.
  const double w = 2 * std::numbers::pi * loop.bandwidth_Hz();
  const double mag = loop.a2_per_s2 / std::hypot(loop.a2_per_s2 - w * w, loop.b_per_s * w);
  EXPECT_NEAR(mag, 1 / std::sqrt(2.0), 1e-12);
}

// Derived arm: b_m = K_e / (K_m K_p) = 1.8 / 8.2054e-4 = 2193.7 N s/m, m_m = T_m b_m = 2.413 kg.
TEST(LinearMotor, DerivedMassAndDamping) {
  const LinearMotorParams p;
  EXPECT_NEAR(p.damping_N_s_per_m(), 1.8 / (29.41 * 2.79e-5), 1e-9);
  EXPECT_NEAR(p.mass_kg(), 0.0011 * p.damping_N_s_per_m(), 1e-12);
  EXPECT_DOUBLE_EQ(p.max_force_N(), 18.0);
}

// The simulated device in position mode responds to a sine at the computed
// bandwidth with amplitude 1/sqrt(2): the model and the closed form agree
// (0.5 % for the 1 kHz zero-order hold of the reference and the finite run).
TEST(LinearMotor, SimulatedResponseAtBandwidthIsMinus3dB) {
  LinearMotorParams p;
  p.position_resolution_m = 0;  // read the true position
  VirtualMasterDevice dev(p, nullptr);
  const double f = position_loop(p).bandwidth_Hz(), dt = 1e-3, A = 1e-4;  // 0.1 mm: no saturation
  double peak = 0;
  for (int i = 0; i < 12000; ++i) {
    const double t = i * dt;
    dev.command_position(A * std::sin(2 * std::numbers::pi * f * t));
    dev.advance(t, dt);
    if (t > 12000 * dt - 2.0 / f) peak = std::max(peak, std::abs(dev.true_position_m()));
  }
  EXPECT_NEAR(peak / A, 1 / std::sqrt(2.0), 0.005);
}

// Torque mode: the arm reaches the terminal velocity F / b_m after a few T_m (Eq. 5.7).
TEST(LinearMotor, TorqueModeTerminalVelocity) {
  LinearMotorParams p;
  VirtualMasterDevice dev(p, nullptr);
  for (int i = 0; i < 50; ++i) {
    dev.command_force(1.8);
    dev.advance(i * 1e-3, 1e-3);
  }
  EXPECT_NEAR(dev.true_velocity_m_per_s(), 1.8 / p.damping_N_s_per_m(), 1e-9);
  EXPECT_NEAR(dev.motor_force_N(), 1.8, 1e-12);
}

// The amplifier saturates at +-10 V: the motor force never exceeds K_e * 10 V = 18 N.
TEST(LinearMotor, MotorForceSaturatesAtAmplifierLimit) {
  VirtualMasterDevice dev(LinearMotorParams{}, nullptr);
  dev.command_force(500);
  dev.advance(0, 1e-3);
  EXPECT_DOUBLE_EQ(dev.motor_force_N(), 18.0);
  dev.command_position(-0.005);  // 5 mm error * G = 50 V -> clipped
  dev.advance(1e-3, 1e-3);
  EXPECT_DOUBLE_EQ(dev.motor_force_N(), -18.0);
}

TEST(LinearMotor, EndStopsHoldTheArmInItsTravel) {
  ConstantHand hand(18);
  VirtualMasterDevice dev(LinearMotorParams{}, &hand);
  dev.command_force(18);
  for (int i = 0; i < 5000; ++i) dev.advance(i * 1e-3, 1e-3);  // 36 N for 5 s would travel 8 cm
  EXPECT_DOUBLE_EQ(dev.true_position_m(), 0.01);
  EXPECT_EQ(dev.true_velocity_m_per_s(), 0.0);
}

// Sensors: position in steps of 0.004 cm, force in steps of 0.1 N within +-18 N.
TEST(LinearMotor, SensorsQuantizeAndClip) {
  ConstantHand hand(0.1234);
  VirtualMasterDevice dev(LinearMotorParams{}, &hand, 0.000123);
  dev.advance(0, 1e-3);
  const MasterSample s = dev.read();
  EXPECT_NEAR(s.position_m, 120e-6, 1e-12);  // 123 um -> 3 steps of 40 um
  EXPECT_NEAR(s.operator_force_N, 0.1, 1e-12);
  hand.F = 30;
  dev.advance(1e-3, 1e-3);
  EXPECT_NEAR(dev.read().operator_force_N, 18.0, 1e-12);
}

// Coulomb friction holds the arm while the drive is below it.
TEST(LinearMotor, CoulombFrictionSticks) {
  LinearMotorParams p;
  p.coulomb_friction_N = 3.15;
  ConstantHand hand(2.0);
  VirtualMasterDevice dev(p, &hand);
  for (int i = 0; i < 100; ++i) dev.advance(i * 1e-3, 1e-3);
  EXPECT_EQ(dev.true_position_m(), 0.0);
  hand.F = 5.0;
  for (int i = 0; i < 100; ++i) dev.advance(0.1 + i * 1e-3, 1e-3);
  EXPECT_NEAR(dev.true_velocity_m_per_s(), (5.0 - 3.15) / p.damping_N_s_per_m(), 1e-9);
}

TEST(LinearMotor, ParameterFilesAreStrict) {
  const auto p = linear_motor_params_from_json(
      json::parse_file(TELENANO_SOURCE_DIR "/assets/params/haptics/master-linear-motor.json"), "motor");
  EXPECT_DOUBLE_EQ(p.T_m_s, 0.0011);
  EXPECT_THROW(linear_motor_params_from_json(json::parse(R"({"T_m_s": 0.001, "tm": 1})"), "x"), InputError);
  EXPECT_THROW(linear_motor_params_from_json(json::parse(R"({"T_m_s": -1})"), "x"), InputError);
  EXPECT_THROW(linear_motor_params_from_json(json::parse(R"({"min_position_m": 0.02})"), "x"), InputError);
  try {
    linear_motor_params_from_json(json::parse(R"({"G_V_per_m": "high"})"), "motor.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("G_V_per_m"), std::string::npos);
  }
}

// The arm's reader runs on the parameter schema's machinery
// (physics/params/field_schema.hpp): a value out of range is refused with
// the range, its unit and the field's meaning; a misspelt key gets the
// nearest known one; a struct built in code is held to the same rows, and
// to_json writes every row back.
TEST(LinearMotor, ParameterRowsGiveRangeUnitMeaningAndNearestKey) {
  const auto message = [](const char* text) -> std::string {
    try {
      linear_motor_params_from_json(json::parse(text), "motor.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string range = message(R"({"T_m_s": 20})");
  EXPECT_NE(range.find("motor.json: 'T_m_s' = 20 is outside [1e-06, 10] s (motor time constant"), std::string::npos)
      << range;
  EXPECT_NE(range.find("Table 4.1"), std::string::npos) << range;
  const std::string typo = message(R"({"T_m": 0.001})");
  EXPECT_NE(typo.find("unknown key 'T_m'"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean 'T_m_s'?"), std::string::npos) << typo;
  EXPECT_NE(message(R"({"end_stops": 1})").find("true or false"), std::string::npos);

  LinearMotorParams p;
  p.G_V_per_m = 0;  // was "must be > 0"; now the row's range
  try {
    validate(p);
    FAIL() << "a zero loop gain was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'G_V_per_m' = 0 is outside [0.001, 1000000000] V/m"), std::string::npos)
        << e.what();
  }
  const json::Value v = to_json(LinearMotorParams{});
  for (const auto& f : linear_motor_fields()) EXPECT_NE(v.find(f.key), nullptr) << f.key;
  EXPECT_EQ(linear_motor_fields().size() + 1, v.as_object().size());  // and end_stops
  const LinearMotorParams back = linear_motor_params_from_json(v, "round trip");
  EXPECT_EQ(back.T_m_s, LinearMotorParams{}.T_m_s);
  EXPECT_EQ(back.max_position_m, LinearMotorParams{}.max_position_m);
}

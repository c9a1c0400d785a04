// Pushing in any direction (issue 17, docs/pushing.md Sec. 2 "Cantilever"
// and Sec. 7): a push across the beam (phi = 90 deg) sees the torsional
// compliance c1 of Eq. 3.3 instead of the coupled bending along the axis,
// and its lateral (torsional) deflection carries the friction force.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "physics/pushing/push_run.hpp"
#include "physics/pushing/push_static.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

Params preset(const std::string& overrides) {
  return load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-7.5.4.json", parse_overrides(overrides));
}

// The tip holds (mu_ta = 0.8 > tan 30 deg and > tau(30 deg)); the substrate
// of the sliding set (0.1 static, 0.07 kinetic).
const std::string kTipHolds = "friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8";
const std::string kSliding = kTipHolds + ",friction_static_particle_substrate=0.1,friction_kinetic_particle_substrate=0.07";

// c1 = 2 L_z^2/L_y^2 + t_c^2/L_x^2 (Eq. 3.3), by hand from the dimensions.
double c1_by_hand(const Params& p) {
  const double lz = p.cantilever.length_z_m, ly = p.cantilever.length_y_m;
  const double lx = p.cantilever.length_x_m, t = p.cantilever.thickness_m;
  return 2 * lz * lz / (ly * ly) + t * t / (lx * lx);
}

PushRun push(const PushModel& m, double distance, double step) {
  PushRunOptions o;
  o.distance_m = distance;
  o.sample_step_m = step;
  return run_push(m, o);
}

}  // namespace

TEST(PushDirection, AcrossTheBeamTheShearPointIsSetByTheTorsionalCompliance) {
  // Eq. 7.8's locked model (particle does not turn, contacts x 1e6: rigid)
  // with the full compliance. The tip holds, so it stays with the particle
  // while the stage moves: u = -y_s e_s and the cantilever pushes with
  // K e_s y_s. Across the beam (phi = 90 deg, e_s = -X) X is decoupled from
  // Y, Z by Eq. 3.3 and the tilt about X, so the push sees only
  // k_X = k_c / c1 and no normal force: the substrate shears at
  // y*_90 = mu_s A_as c1 / k_c. Along the beam (phi = 0) the coupled
  // y*_0 = mu_s A_as / (K_YY - mu_s K_ZY) of the existing locked form.
  PushOptions o;
  o.lock_rotation = true;
  o.contact_stiffness_scale = 1e6;
  const Params p90 = preset(kTipHolds + ",push_direction_deg=90");
  const PushModel m90 = make_push_model(p90, o);
  const PushModel m0 = make_push_model(preset(kTipHolds), o);
  const double c1 = c1_by_hand(p90), kc = p90.cantilever.stiffness_N_per_m;
  // The preset: 2 (6.7/155)^2 + (2/50)^2 = 5.337e-3, k_X = 1499 N/m.
  EXPECT_NEAR(c1, 5.337e-3, 1e-6);
  const double mu = p90.pushing.friction_static_particle_substrate;
  const double y90 = mu * m90.substrate.adhesion_N * c1 / kc;

  const PushRun r90 = push(m90, 4 * y90, y90 / 100);
  ASSERT_EQ(r90.final_state.shear, ShearKind::substrate);
  EXPECT_EQ(r90.final_state.faults, 0);
  // 1 %: the remaining contact compliance (x 1e6 Hertz/Mindlin, 1e-4 of the
  // cantilever's) and the 1 % steps the shear is interpolated between.
  EXPECT_NEAR(r90.final_state.shear_stage_m, y90, 0.01 * y90);
  // The measured normal deflection sees none of it (e_n . e_s = 0 at 90 deg):
  // zeta_z* stays below 1e-3 of y*, where along the axis it is -y* sin(alpha).
  EXPECT_LT(std::abs(r90.final_state.shear_zeta_z_m), 1e-3 * y90);

  const ShearPoint closed0 = locked_shear_point(m0);
  ASSERT_TRUE(closed0.exists);
  const PushRun r0 = push(m0, 4 * closed0.stage_m, closed0.stage_m / 100);
  ASSERT_EQ(r0.final_state.shear, ShearKind::substrate);
  // Softer across the beam, by exactly the compliance's ratio: 2 % (each
  // shear point to 1 %).
  const Eigen::Matrix3d& K0 = m0.frame.stiffness_N_per_m;  // (s, l, z) at phi = 0
  const double ratio = (K0(0, 0) - mu * K0(2, 0)) * c1 / kc;
  EXPECT_GT(ratio, 1.5);  // 5706 - 0.3 K_ZY against 1934 N/m
  EXPECT_NEAR(r90.final_state.shear_stage_m / r0.final_state.shear_stage_m, ratio, 0.02 * ratio);
}

TEST(PushDirection, TheTorsionalSignalCarriesTheFriction) {
  // A sliding particle pushed across the beam: in steady sliding the tip's
  // force along the push balances the substrate friction mu_k P_H, and
  // across the beam that force is all in the torsion (X decoupled):
  // F = (k_c / c1) |zeta_lateral|. So mu read from the lateral signal,
  // (k_c/c1) |zeta_lateral| / P_H, is mu_as^k; its sign follows the push
  // direction (+90: the tip twists toward -X, -90: toward +X).
  struct Case {
    double phi_deg, mu_k;
  };
  for (const Case c : {Case{90, 0.07}, Case{-90, 0.07}, Case{90, 0.03}, Case{90, 0.12}}) {
    const std::string mu = std::to_string(c.mu_k);
    const Params p = preset(kTipHolds + ",friction_static_particle_substrate=" + std::to_string(c.mu_k + 0.03) +
                            ",friction_kinetic_particle_substrate=" + mu + ",push_direction_deg=" +
                            std::to_string(c.phi_deg));
    const PushModel m = make_push_model(p);
    const PushRun r = push(m, 0.6e-6, 0);
    ASSERT_EQ(r.final_state.faults, 0);
    EXPECT_EQ(r.motion.behaviour, PushBehaviour::sliding) << c.phi_deg << " " << c.mu_k;
    const PushSample& last = r.history.back();
    ASSERT_TRUE(last.substrate_slipping) << c.phi_deg;
    const double kX = p.cantilever.stiffness_N_per_m / c1_by_hand(p);
    const double friction_from_torsion = kX * std::abs(last.zeta_lateral_m);
    // 1 %: the particle is not quite steady (damping b V ~ 1e-12 N and its
    // acceleration are nothing; the tip's lateral friction and the pivoting
    // moment stay below 1e-3 of it by symmetry).
    EXPECT_NEAR(friction_from_torsion, std::abs(last.forces.substrate_friction_N),
                0.01 * std::abs(last.forces.substrate_friction_N))
        << c.phi_deg << " " << c.mu_k;
    EXPECT_NEAR(friction_from_torsion / last.forces.substrate_load_N, c.mu_k, 0.01 * c.mu_k)
        << c.phi_deg << " " << c.mu_k;
    EXPECT_EQ(last.zeta_lateral_m < 0, c.phi_deg > 0) << c.phi_deg;
  }
}

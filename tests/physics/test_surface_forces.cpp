// Surface forces (thesis Sec. 6.3, 7.3.1, ERRATA): the worked numbers that
// follow from their inputs, the shapes of each law, the capillary
// hysteresis, and the continuity of the laws made continuous.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "physics/contact/contact.hpp"
#include "physics/forces/surface_forces.hpp"
#include "physics/params/params.hpp"
#include "tests/common/preset_params.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

constexpr double pi = std::numbers::pi;

Params preset(const std::string& name, const std::string& overrides = "") {
  return test_util::preset_params(name, overrides);
}

// Largest |F(x + e) - F(x - e)| relative to `scale` for a tiny e: a
// continuity check of F at x (a jump would show as O(1)).
template <class F>
double jump_at(F f, double x, double scale) {
  const double e = 1e-9 * x;
  return std::abs(f(x + e) - f(x - e)) / scale;
}

}  // namespace

TEST(SurfaceForces, HamakerCombinationSiO2WaterMica) {
  // Sec. 6.3.1: H = sqrt((4 - 0.37)(1.35 - 0.37)) 1e-19 = 1.886e-19 J,
  // printed "H ~ 1.89e-19 J" (3 digits: tolerance half a unit of the last).
  const double H = hamaker_combined_J(4e-19, 0.37e-19, 1.35e-19);
  EXPECT_NEAR(H, 1.89e-19, 0.005e-19);
  EXPECT_NEAR(H, std::sqrt(3.63 * 0.98) * 1e-19, 1e-33);
  // No liquid: the geometric mean; a liquid "between" the two: no attraction.
  EXPECT_NEAR(hamaker_combined_J(4e-19, 0, 1e-19), 2e-19, 1e-33);
  EXPECT_EQ(hamaker_combined_J(4e-19, 2e-19, 1e-19), 0.0);
}

TEST(SurfaceForces, LennardJonesSigmaAndForceMinimum) {
  const double a0 = 1.98e-10;
  // sigma = 30^(1/6) a0: Table 6.2's sigma = 3.49 A belongs to a0 = 1.98 A.
  EXPECT_NEAR(lennard_jones_sigma_m(a0), 3.49e-10, 0.005e-10);
  EXPECT_NEAR(lennard_jones_sigma_m(a0) / a0, std::pow(30.0, 1.0 / 6.0), 1e-15);

  SurfaceForceParams s;
  s.radius_m = 30e-9;
  s.hamaker_J = 2.03e-19;
  s.a0_m = a0;
  const double scale = s.hamaker_J * s.radius_m / (6 * a0 * a0);  // F0 sigma^2 / a0^2
  // Eq. 6.2 with sigma = 30^(1/6) a0 vanishes at h = a0 (the contact point).
  EXPECT_LT(std::abs(vdw_force_N(s, a0)) / scale, 1e-14);
  // ... written with sigma explicitly, as printed:
  const double sigma = lennard_jones_sigma_m(a0), F0 = s.hamaker_J * s.radius_m / (6 * sigma * sigma);
  for (double h : {2.2e-10, 3e-10, 1e-9}) {
    const double printed = -F0 * (sigma * sigma / (h * h) - std::pow(sigma, 8) / (30 * std::pow(h, 8)));
    EXPECT_NEAR(vdw_force_N(s, h), printed, 1e-12 * std::abs(printed)) << h;
  }
  // The force minimum is at 4^(1/6) a0: golden-section search on the force.
  double lo = a0, hi = 3 * a0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = hi - (hi - lo) / std::numbers::phi, m2 = lo + (hi - lo) / std::numbers::phi;
    if (vdw_force_N(s, m1) < vdw_force_N(s, m2))
      hi = m2;
    else
      lo = m1;
  }
  // The minimum of a smooth function is located to ~sqrt(machine eps).
  EXPECT_NEAR(0.5 * (lo + hi), lennard_jones_force_minimum_m(a0), 1e-7 * a0);
  EXPECT_NEAR(lennard_jones_force_minimum_m(a0) / a0, std::pow(4.0, 1.0 / 6.0), 1e-15);
  // Its depth: -(H R/6)(1/h^2 - a0^6/h^8) at h^6 = 4 a0^6 is -(3/4) H R/(6 h^2).
  const double hm = lennard_jones_force_minimum_m(a0);
  EXPECT_NEAR(vdw_force_N(s, hm), -0.75 * s.hamaker_J * s.radius_m / (6 * hm * hm), 1e-12 * scale);
}

TEST(SurfaceForces, VanDerWaalsInverseSquareRoughnessAndCutoff) {
  SurfaceForceParams s;
  s.radius_m = 30e-9;
  s.hamaker_J = 1e-19;
  s.a0_m = 2e-10;
  s.vdw_form = VdwForm::inverse_square;
  // Eq. 6.1: F = -F0 sigma^2/h^2 = -H R/(6 h^2) (well inside the cut-off).
  EXPECT_NEAR(vdw_force_N(s, 5e-9), -1e-19 * 30e-9 / (6 * 25e-18), 1e-25);
  // Eq. 6.3: roughness b reduces it by h/(h + b/2).
  SurfaceForceParams r = s;
  r.roughness_m = 4e-9;
  EXPECT_NEAR(vdw_force_N(r, 5e-9), vdw_force_N(s, 5e-9) * 5.0 / 7.0, 1e-25);
  // Zero beyond the 100 nm cut-off, continuous (C1) at both ends of the taper.
  EXPECT_EQ(vdw_force_N(s, 100e-9), 0.0);
  EXPECT_EQ(vdw_force_N(s, 150e-9), 0.0);
  const double scale = std::abs(vdw_force_N(s, 80e-9));
  auto f = [&](double h) { return vdw_force_N(s, h); };
  EXPECT_LT(jump_at(f, 80e-9, scale), 1e-6);
  EXPECT_LT(jump_at(f, 100e-9, scale), 1e-6);
  EXPECT_EQ(cutoff_factor(s, 80e-9), 1.0);
  EXPECT_NEAR(cutoff_factor(s, 90e-9), 0.5, 1e-12);
}

TEST(SurfaceForces, KelvinRadiusUsesTheNaturalLog) {
  // ERRATA: r1 = -0.54 nm / ln(P/P_s); at 40 % that is 0.589 nm (log10 would give 1.357 nm).
  EXPECT_NEAR(kelvin_radius_m(0.40), 0.5893e-9, 0.0001e-9);
  EXPECT_NEAR(kelvin_radius_m(std::exp(-0.54 / 1.06)), 1.06e-9, 1e-18);  // thesis-6.3.4's r1 <-> 60 %
  EXPECT_EQ(kelvin_radius_m(0.0), 0.0);
  EXPECT_LT(kelvin_radius_m(0.2), kelvin_radius_m(0.8));
}

TEST(SurfaceForces, CapillaryIsAttractiveAndBounded) {
  const SurfaceForceParams s = tip_sample_forces(preset("thesis-6.3.4"));
  const double full = -4 * pi * 0.072 * 30e-9;  // -4 pi gamma_L R = -27.1 nN
  const double e = s.film_thickness_m, r1 = s.kelvin_radius_m;
  EXPECT_DOUBLE_EQ(capillary_force_N(s, 0.5 * e, true), full);  // D < 0: bounded (ERRATA), not growing
  EXPECT_DOUBLE_EQ(capillary_force_N(s, 2 * e, true), full);
  EXPECT_NEAR(capillary_force_N(s, 2 * e + r1, true), 0.5 * full, 1e-20);  // linear in D
  EXPECT_EQ(capillary_force_N(s, 2 * e + 2 * r1, true), 0.0);
  EXPECT_EQ(capillary_force_N(s, 2 * e, false), 0.0);  // no meniscus, no force
  for (double h = 0.1e-9; h < 20e-9; h += 0.1e-9) {
    EXPECT_LE(capillary_force_N(s, h, true), 0.0);
    EXPECT_GE(capillary_force_N(s, h, true), full);
  }
}

TEST(SurfaceForces, CapillaryHysteresisFormsAtLlBreaksAtDelta) {
  // Table 6.2: L_l = 0.8 nm, delta = 4 nm, e = 0.4 nm, r1 = 1.2 nm.
  const SurfaceForceParams s = tip_sample_forces(preset("thesis-table-6.2"));
  ASSERT_DOUBLE_EQ(s.formation_m, 0.8e-9);
  ASSERT_DOUBLE_EQ(s.break_m, 4e-9);
  Meniscus m;
  // Approach from 10 nm: no meniscus until h <= L_l.
  for (double h = 10e-9; h > 0.81e-9; h -= 0.01e-9) ASSERT_FALSE(m.update(s, h)) << h;
  EXPECT_TRUE(m.update(s, 0.8e-9));
  // Retract: it holds beyond L_l up to delta, then breaks.
  double h = 0.8e-9;
  for (; h <= 4e-9; h += 0.01e-9) ASSERT_TRUE(m.update(s, h)) << h;
  EXPECT_FALSE(m.update(s, h));
  // So the same h gives different forces on approach and retraction.
  const double h_mid = 1.5e-9;
  EXPECT_EQ(surface_forces(s, h_mid, Phase::approach).cap_N, 0.0);
  EXPECT_LT(surface_forces(s, h_mid, Phase::retract).cap_N, 0.0);
  // The stateless phases agree with the state object on a monotone sweep.
  EXPECT_FALSE(meniscus_present(s, 3e-9, Phase::approach));
  EXPECT_TRUE(meniscus_present(s, 3e-9, Phase::retract));
  EXPECT_FALSE(meniscus_present(s, 4.1e-9, Phase::retract));
}

TEST(SurfaceForces, ElectrostaticEq66AndThreshold) {
  SurfaceForceParams s;
  s.a0_m = 2e-10;
  s.contact_potential_V = 0.25;
  s.area_m2 = 4 * pi * 30e-9 * 1.06e-9;
  s.threshold_m = 2e-10;  // h* = a0: a plain step (Eq. 6.7)
  const double h = 5e-9;
  EXPECT_NEAR(electrostatic_force_N(s, h),
              -vacuum_permittivity_F_per_m * 0.0625 * s.area_m2 / (2 * h * h), 1e-25);
  EXPECT_EQ(electrostatic_force_N(s, 1.9e-10), 0.0);
  // h* > a0: the step becomes a ramp from a0 to h*, continuous at both ends.
  s.threshold_m = 1e-9;
  auto f = [&](double x) { return electrostatic_force_N(s, x); };
  const double scale = std::abs(electrostatic_force_N(s, 1e-9));
  EXPECT_EQ(f(2e-10), 0.0);
  EXPECT_LT(jump_at(f, 2e-10, scale), 1e-6);
  EXPECT_LT(jump_at(f, 1e-9, scale), 1e-6);
}

TEST(SurfaceForces, DerjaguinPairs) {
  const Params p = preset("thesis-7.5.4");
  const SurfaceForceParams ta = tip_particle_forces(p), as = particle_substrate_forces(p);
  const double Rt = 30e-9, Ra = 1e-6;
  EXPECT_NEAR(ta.radius_m, Rt * Ra / (Rt + Ra), 1e-22);  // Eq. 7.3
  EXPECT_DOUBLE_EQ(as.radius_m, Ra);
  EXPECT_NEAR(ta.reduced_modulus_Pa, reduced_modulus_Pa(70e9, 0.3, 79e9, 0.42), 1);
  EXPECT_NEAR(as.reduced_modulus_Pa, reduced_modulus_Pa(79e9, 0.42, 169e9, 0.27), 1);
  // The gamma_L/2 of Eq. 7.3 is a named choice, off by default (ERRATA).
  const SurfaceForceParams halved = tip_particle_forces(preset("thesis-7.5.4", "derjaguin_surface_tension=halve"));
  EXPECT_DOUBLE_EQ(halved.surface_tension_J_per_m2, 0.5 * ta.surface_tension_J_per_m2);
  EXPECT_DOUBLE_EQ(capillary_force_N(halved, 1e-9, true), 0.5 * capillary_force_N(ta, 1e-9, true));
  // Derjaguin vdW of two spheres: -H R~/(6 h^2) in the inverse-square limit.
  SurfaceForceParams inv = ta;
  inv.vdw_form = VdwForm::inverse_square;
  EXPECT_NEAR(vdw_force_N(inv, 5e-9), -2.03e-19 * ta.radius_m / (6 * 25e-18), 1e-25);
}

TEST(SurfaceForces, InteractionLawsAreContinuousAtContact) {
  // Eq. 7.4/7.5 made continuous: the contact branch starts from the
  // non-contact sum at a0, in either meniscus state, for all three pairs,
  // with a plain threshold and with a ramped one (h* > a0).
  for (const std::string extra : {"", "electrostatic_threshold_m=1e-9"}) {
    const Params p = preset("thesis-7.5.4", extra);
    for (const SurfaceForceParams& s : {tip_sample_forces(p), tip_particle_forces(p), particle_substrate_forces(p)}) {
      for (bool meniscus : {false, true}) {
        auto f = [&](double h) { return interaction_force_N(s, h, meniscus); };
        const double scale = 4 * pi * s.surface_tension_J_per_m2 * s.radius_m;
        EXPECT_LT(jump_at(f, s.a0_m, scale), 1e-7) << "a0, meniscus " << meniscus << " " << extra;
        EXPECT_LT(jump_at(f, s.threshold_m, scale), 1e-6) << "h*, meniscus " << meniscus << " " << extra;
        EXPECT_LT(jump_at(f, s.cutoff_m, scale), 1e-9);
        EXPECT_LT(jump_at(f, s.cutoff_m - s.cutoff_width_m, scale), 1e-9);
        // With the default break distance the retraction side is continuous at delta too.
        EXPECT_LT(jump_at([&](double h) { return surface_forces(s, h, Phase::retract).total_N; }, s.break_m, scale),
                  1e-6);
      }
    }
  }
}

TEST(SurfaceForces, ContactBranchIsTheThesisFormWithAMeniscus) {
  // With a meniscus, a0 <= 2e and no electrostatics, Eq. 7.4:
  // F = -4 pi R gamma_L + (4/3) sqrt(R) E* (a0 - h)^(3/2) (K of Ch. 7 is E*).
  const Params p = preset("thesis-7.5.4", "particle_substrate_contact_potential_V=0");
  const SurfaceForceParams s = particle_substrate_forces(p);
  ASSERT_LE(s.a0_m, 2 * s.film_thickness_m);
  for (double depth : {0.0, 0.1e-9, 1e-9}) {
    const double h = s.a0_m - depth;
    const double thesis = -4 * pi * s.radius_m * 0.072 + 4.0 / 3.0 * std::sqrt(s.radius_m) * s.reduced_modulus_Pa *
                                                           std::pow(depth, 1.5);
    EXPECT_NEAR(interaction_force_N(s, h, true), thesis, 1e-9 * std::abs(thesis) + 1e-20) << depth;
  }
}

TEST(SurfaceForces, ThesisOrderingInSec634) {
  // Sec. 6.3.4 / Fig. 6.5: F_cap > F_vdw > F_el in magnitude near the surface.
  const SurfaceForceParams s = tip_sample_forces(preset("thesis-6.3.4"));
  for (double h : {0.5e-9, 1e-9, 5e-9}) {
    const SurfaceForces f = surface_forces(s, h, Phase::approach);
    EXPECT_GT(std::abs(f.cap_N), std::abs(f.vdw_N)) << h;
    EXPECT_GT(std::abs(f.vdw_N), std::abs(f.el_N)) << h;
    EXPECT_DOUBLE_EQ(f.total_N, f.vdw_N + f.cap_N + f.el_N);
  }
}

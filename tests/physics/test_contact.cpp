// Contact mechanics (thesis Sec. 6.4, ERRATA): Hertz closed forms, DMT and
// JKR characteristic points, the JKR inverse, the MD limits (lambda -> 0:
// DMT, lambda -> inf: JKR), MD accuracy (double against long double) and
// the Si/Si lambda computed from its inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "physics/contact/contact.hpp"
#include "physics/contact/contact_md.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

constexpr double pi = std::numbers::pi;

// Si tip on Si (Sec. 6.4.5 inputs): R = 30 nm, E = 110 GPa, nu = 0.27, w = 0.144, z0 = 0.198 nm.
ContactInputs si_si() {
  ContactInputs in;
  in.radius_m = 30e-9;
  in.reduced_modulus_Pa = reduced_modulus_Pa(110e9, 0.27, 110e9, 0.27);
  in.work_J_per_m2 = 0.144;
  in.z0_m = 1.98e-10;
  return in;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Residual of MD Eq. (1) at (A, m = 1 + eps) in long double, written
// independently of the solver (acos(1/m) as atan(sqrt(m^2 - 1)), m^2 - 1 as
// eps (2 + eps) so that m near 1 keeps its digits).
long double md_residual(long double lambda, long double A, long double eps) {
  const long double s2 = eps * (2 + eps), s = std::sqrt(s2), t = std::atan(s), m = 1 + eps;
  return lambda * A * A / 2 * (s + (s2 - 1) * t) + 4 * lambda * lambda * A / 3 * (s * t - (m - 1)) - 1;
}

}  // namespace

TEST(Contact, ReducedModulusAndTheTwoKs) {
  const double E = reduced_modulus_Pa(110e9, 0.27, 110e9, 0.27);
  EXPECT_NEAR(E, 110e9 / (2 * (1 - 0.27 * 0.27)), 1e-3);
  EXPECT_DOUBLE_EQ(K_from_reduced_modulus_Pa(E), 4 * E / 3);
  const auto m = make_contact_model(ContactModelKind::hertz, si_si());
  EXPECT_DOUBLE_EQ(m->reduced_modulus_Pa(), E);
  EXPECT_DOUBLE_EQ(m->K_Pa(), 4 * E / 3);
}

TEST(Contact, HertzSphereConeAndPunchClosedForms) {
  ContactInputs in = si_si();
  const double E = in.reduced_modulus_Pa, R = in.radius_m, d = 0.5e-9;
  auto sphere = make_contact_model(ContactModelKind::hertz, in);
  ContactPoint p = sphere->at_penetration(d);
  EXPECT_NEAR(p.contact_radius_m, std::sqrt(R * d), 1e-22);
  EXPECT_NEAR(p.load_N, 4.0 / 3.0 * E * std::sqrt(R) * std::pow(d, 1.5), 1e-12 * p.load_N);  // P = K a^3/R
  EXPECT_NEAR(sphere->at_load(p.load_N).penetration_m, d, 1e-12 * d);
  EXPECT_FALSE(sphere->at_penetration(-1e-12).in_contact);
  EXPECT_EQ(sphere->pulloff_N(), 0.0);

  in.shape = ContactGeometry::cone;
  in.half_angle_rad = 35 * pi / 180;
  auto cone = make_contact_model(ContactModelKind::hertz, in);
  p = cone->at_penetration(d);
  const double tan_psi = std::tan(in.half_angle_rad);
  EXPECT_NEAR(p.contact_radius_m, 2 / pi * tan_psi * d, 1e-22);  // ERRATA Eq. 6.13
  EXPECT_NEAR(p.load_N, 2 / pi * E * tan_psi * d * d, 1e-12 * p.load_N);
  // P = K a delta with K = 2E*/m, m = 2 for the cone (Eq. 6.11).
  EXPECT_NEAR(p.load_N, E * p.contact_radius_m * d, 1e-12 * p.load_N);
  EXPECT_NEAR(cone->at_load(p.load_N).penetration_m, d, 1e-12 * d);

  in.shape = ContactGeometry::flat_punch;
  auto punch = make_contact_model(ContactModelKind::hertz, in);
  p = punch->at_penetration(d);
  EXPECT_DOUBLE_EQ(p.contact_radius_m, R);
  EXPECT_NEAR(p.load_N, 2 * E * R * d, 1e-12 * p.load_N);  // m = 1: K = 2E*
  EXPECT_NEAR(punch->at_load(p.load_N).penetration_m, d, 1e-12 * d);

  EXPECT_THROW(make_contact_model(ContactModelKind::jkr, in), InputError);  // JKR is a sphere model
}

TEST(Contact, DmtCharacteristicPoints) {
  const ContactInputs in = si_si();
  const auto m = make_contact_model(ContactModelKind::dmt, in);
  const double w = in.work_J_per_m2, R = in.radius_m, K = 4 * in.reduced_modulus_Pa / 3;
  EXPECT_NEAR(m->pulloff_N(), -2 * pi * w * R, 1e-12 * 2 * pi * w * R);  // Eq. 6.15
  EXPECT_EQ(m->contact_radius_at_pulloff_m(), 0.0);
  EXPECT_NEAR(m->contact_radius_zero_load_m(), std::cbrt(2 * pi * w * R * R / K), 1e-21);
  const ContactPoint p = m->at_contact_radius(3e-9);
  EXPECT_NEAR(p.load_N, K * 27e-27 / R - 2 * pi * w * R, 1e-20);
  EXPECT_NEAR(p.penetration_m, 9e-18 / R, 1e-22);
}

TEST(Contact, JkrCorrectedFormsAndInverse) {
  const ContactInputs in = si_si();
  const auto m = make_contact_model(ContactModelKind::jkr, in);
  const double w = in.work_J_per_m2, R = in.radius_m, K = 4 * in.reduced_modulus_Pa / 3;
  // ERRATA Eq. 6.16 (6 pi): P = K a^3/R - sqrt(6 pi w K a^3), delta = a^2/R - (2/3) sqrt(6 pi w a/K).
  for (double a : {0.5e-9, 2e-9, 5e-9}) {
    const ContactPoint p = m->at_contact_radius(a);
    EXPECT_NEAR(p.load_N, K * a * a * a / R - std::sqrt(6 * pi * w * K * a * a * a), 1e-12 * std::abs(p.load_N));
    EXPECT_NEAR(p.penetration_m, a * a / R - 2.0 / 3.0 * std::sqrt(6 * pi * w * a / K),
                1e-12 * std::abs(p.penetration_m));
  }
  EXPECT_NEAR(m->pulloff_N(), -1.5 * pi * w * R, 1e-12 * pi * w * R);
  EXPECT_NEAR(m->contact_radius_at_pulloff_m(), std::cbrt(1.5 * pi * w * R * R / K), 1e-21);
  EXPECT_NEAR(m->contact_radius_zero_load_m(), std::cbrt(6 * pi * w * R * R / K), 1e-21);
  // The inverse a^3 = R/K (P + 3 pi w R + sqrt(6 pi w R P + (3 pi w R)^2)) reproduces P(a)
  // over the stable branch, down to the pull-off.
  for (double P : {-1.5 * pi * w * R, -1e-8, 0.0, 1e-8, 1e-6}) {
    const ContactPoint p = m->at_load(P);
    ASSERT_TRUE(p.in_contact) << P;
    const double a3 = R / K * (P + 3 * pi * w * R + std::sqrt(std::max(0.0, 6 * pi * w * R * P + 9 * pi * pi * w * w * R * R)));
    EXPECT_NEAR(p.contact_radius_m, std::cbrt(a3), 1e-12 * std::cbrt(a3)) << P;
    EXPECT_NEAR(m->at_contact_radius(p.contact_radius_m).load_N, P, 1e-10 * std::abs(m->pulloff_N())) << P;
  }
  EXPECT_FALSE(m->at_load(-1.6 * pi * w * R).in_contact);
  // Displacement control: the fixed-grip branch inverts delta(a) for a >= a_f.
  for (double d : {m->min_penetration_m(), 0.5 * m->min_penetration_m(), 0.0, 1e-9}) {
    const ContactPoint p = m->at_penetration(d);
    ASSERT_TRUE(p.in_contact) << d;
    EXPECT_NEAR(m->at_contact_radius(p.contact_radius_m).penetration_m, d, 1e-9 * std::abs(m->min_penetration_m()));
    EXPECT_GE(p.contact_radius_m, std::cbrt(pi * w * R * R / (6 * K)) * (1 - 1e-9));
  }
  EXPECT_NEAR(m->load_at_min_penetration_N(), -5.0 / 6.0 * pi * w * R, 1e-9 * pi * w * R);
  EXPECT_FALSE(m->at_penetration(1.01 * m->min_penetration_m()).in_contact);
}

TEST(Contact, MdTendsToDmtForSmallLambda) {
  // The MD correction to DMT is the Dugdale zone term (4/3) lambda A sqrt(m^2 - 1)
  // ~ (8/3) sqrt(lambda/pi) for the wide zone of small lambda, so the curves
  // approach DMT like sqrt(lambda): tolerance 2 sqrt(lambda) (1 + A), and a
  // 100x smaller lambda must bring them ~10x closer.
  auto max_error = [](double lambda) {
    md::Solver<double> s(lambda);
    double err = 0;
    for (double A : {0.3, 0.7, 1.0, 1.5, 2.0, 3.0}) {
      const md::Point<double> p = s.at_A(A);
      const double e = std::max(std::abs(p.P - (A * A * A - 2)), std::abs(p.D - A * A)) / (1 + A);
      EXPECT_LT(e, 2 * std::sqrt(lambda)) << "lambda " << lambda << " A " << A;
      err = std::max(err, e);
    }
    EXPECT_NEAR(s.pulloff().P, -2.0, 2 * std::sqrt(lambda));
    return err;
  };
  const double e2 = max_error(1e-2), e4 = max_error(1e-4), e3 = max_error(1e-3);
  EXPECT_LT(e3, 2 * std::sqrt(1e-3));
  EXPECT_NEAR(e2 / e4, 10.0, 3.0);  // sqrt(lambda) convergence
}

TEST(Contact, MdTendsToJkrForLargeLambda) {
  // The Dugdale zone shrinks like m - 1 ~ 3/(4 lambda^2 A): the JKR terms are
  // the leading order in sqrt(m - 1) and the corrections are O(m - 1), so the
  // curves approach JKR like 1/lambda^2: tolerance 4 (1 + A)/lambda^2, and
  // 10x larger lambda must bring them ~100x closer.
  auto max_error = [](double lambda) {
    md::Solver<double> s(lambda);
    double err = 0;
    for (double A : {0.6, 1.0, 1.5, 2.0, 3.0}) {
      const md::Point<double> p = s.at_A(A);
      const double P_jkr = A * A * A - std::sqrt(6 * A * A * A), D_jkr = A * A - 2.0 / 3.0 * std::sqrt(6 * A);
      const double e = std::max(std::abs(p.P - P_jkr), std::abs(p.D - D_jkr));
      EXPECT_LT(e, 4 * (1 + A) / (lambda * lambda)) << "lambda " << lambda << " A " << A;
      err = std::max(err, e);
    }
    EXPECT_NEAR(s.pulloff().P, -1.5, 8 / (lambda * lambda));
    EXPECT_NEAR(s.pulloff().A, std::cbrt(1.5), 8 / (lambda * lambda));
    EXPECT_NEAR(s.fixed_grip().P, -5.0 / 6.0, 8 / (lambda * lambda));
    return err;
  };
  const double e100 = max_error(100), e1000 = max_error(1000);
  EXPECT_NEAR(e100 / e1000, 100.0, 30.0);
}

TEST(Contact, MdSolvedToFullPrecisionForLambda1e3To1e3) {
  // double against long double (64-bit mantissa): the required 1e-9
  // relative is met with margin for every lambda in [1e-3, 1e3].
  for (double lambda = 1e-3; lambda <= 1.0001e3; lambda *= std::sqrt(10.0)) {
    md::Solver<double> d(lambda);
    md::Solver<long double> l(lambda);
    EXPECT_LT(rel(d.pulloff().P, double(l.pulloff().P)), 1e-9) << lambda;
    EXPECT_LT(std::abs(d.pulloff().A - double(l.pulloff().A)), 1e-9 * std::max(1.0, double(l.pulloff().A))) << lambda;
    EXPECT_LT(rel(d.zero_load().A, double(l.zero_load().A)), 1e-9) << lambda;
    EXPECT_LT(std::abs(d.fixed_grip().D - double(l.fixed_grip().D)), 1e-9 * std::abs(double(l.fixed_grip().D)) + 1e-12)
        << lambda;
    for (double A : {0.01, 0.3, 1.0, 3.0, 30.0}) {
      const md::Point<double> p = d.at_A(A);
      const md::Point<long double> q = l.at_A(A);
      EXPECT_LT(std::abs(p.P - double(q.P)), 1e-9 * std::max(1.0, std::abs(double(q.P)))) << lambda << " " << A;
      EXPECT_LT(std::abs(p.D - double(q.D)), 1e-9 * std::max(1.0, std::abs(double(q.D)))) << lambda << " " << A;
      // And the solution satisfies Eq. (1).
      const long double eps = std::exp((long double)d.u_at_A(A));
      EXPECT_LT(std::abs(md_residual(lambda, A, eps)), 1e-12L) << lambda << " " << A;
    }
    // Inverses on the stable branches.
    md::Point<double> p;
    for (double P : {d.pulloff().P * 0.999, 0.0, 5.0, 1e3}) {
      ASSERT_TRUE(d.at_load(P, p)) << lambda;
      EXPECT_LT(std::abs(p.P - P), 1e-9 * std::max(1.0, std::abs(P))) << lambda << " P " << P;
    }
    for (double D : {d.fixed_grip().D * 0.999, 0.0, 5.0, 1e3}) {
      ASSERT_TRUE(d.at_penetration(D, p)) << lambda;
      EXPECT_LT(std::abs(p.D - D), 1e-9 * std::max(1.0, std::abs(D))) << lambda << " D " << D;
    }
    EXPECT_FALSE(d.at_load(d.pulloff().P - 1e-6, p));
    EXPECT_FALSE(d.at_penetration(d.fixed_grip().D - 1e-6, p));
  }
}

TEST(Contact, MdPulloffWithinTheCarpickFitsTwoPercent) {
  // ERRATA: the Carpick-Ogletree-Salmeron fit is only good to ~2 %; the
  // exact pull-off must lie within 2.5 % of it (a plausibility check only).
  for (double lambda : {0.1, 0.3, 1.0, 3.0, 10.0}) {
    const double x = 4.04 * std::pow(lambda, 1.4);
    const double fit = 7.0 / 4.0 - 0.25 * (x - 1) / (x + 1);
    EXPECT_NEAR(-md::Solver<double>(lambda).pulloff().P, fit, 0.025 * fit) << lambda;
  }
}

TEST(Contact, SiSiLambdaFromItsInputs) {
  // lambda = 2 sigma0 (R/(pi w K^2))^(1/3), sigma0 = 1.03 w/z0 (ERRATA). The
  // thesis prints 0.367, which does not follow from its inputs; this is the
  // value that does (reported, not compared with the print).
  const ContactInputs in = si_si();
  const double K = 4 * in.reduced_modulus_Pa / 3;
  const double expected = 2 * 1.03 * 0.144 / 1.98e-10 * std::cbrt(30e-9 / (pi * 0.144 * K * K));
  const auto m = make_contact_model(ContactModelKind::md, in);
  EXPECT_NEAR(m->maugis_lambda(), expected, 1e-12 * expected);
  EXPECT_NEAR(m->maugis_lambda(), 0.3291, 0.0001);
  std::cout << "[ info ] Si/Si Maugis lambda from its inputs = " << m->maugis_lambda()
            << " (Johnson-Greenwood sigma0: "
            << maugis_lambda(in.radius_m, in.work_J_per_m2, in.reduced_modulus_Pa, in.z0_m,
                             Sigma0Convention::johnson_greenwood)
            << "), Tabor mu = " << m->tabor_mu() << ", MD pull-off = " << m->pulloff_N() << " N\n";
  // The same set from its preset file.
  const Params p = load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/thesis-si-si.json");
  EXPECT_NEAR(make_contact_model(ContactModelKind::md, contact_inputs(p))->maugis_lambda(), expected, 1e-12);
}

TEST(Contact, LambdaAndTaborMuRelation) {
  // With the Johnson-Greenwood sigma0, lambda = (32/(9 sqrt 3)) (9/(16 pi))^(1/3) mu = 1.1570 mu.
  const ContactInputs in = si_si();
  const double mu = tabor_mu(in.radius_m, in.work_J_per_m2, in.reduced_modulus_Pa, in.z0_m);
  const double lam = maugis_lambda(in.radius_m, in.work_J_per_m2, in.reduced_modulus_Pa, in.z0_m,
                                   Sigma0Convention::johnson_greenwood);
  EXPECT_NEAR(lam / mu, 32 / (9 * std::sqrt(3.0)) * std::cbrt(9 / (16 * pi)), 1e-12);
  EXPECT_NEAR(lam / mu, 1.1570, 0.0001);
}

TEST(Contact, MdModelInSiUnitsMatchesTheDimensionlessSolver) {
  const ContactInputs in = si_si();
  const auto m = make_contact_model(ContactModelKind::md, in);
  const MaugisUnits u = maugis_units(in);
  md::Solver<double> s(m->maugis_lambda());
  EXPECT_NEAR(m->pulloff_N(), s.pulloff().P * u.P_N, 1e-12 * u.P_N);
  EXPECT_NEAR(m->contact_radius_at_pulloff_m(), s.pulloff().A * u.a_m, 1e-12 * u.a_m);
  EXPECT_NEAR(m->penetration_at_pulloff_m(), s.pulloff().D * u.delta_m, 1e-12 * u.delta_m);
  // Between the DMT and JKR pull-offs (2 and 1.5 pi w R).
  EXPECT_LT(m->pulloff_N(), -1.5 * pi * in.work_J_per_m2 * in.radius_m);
  EXPECT_GT(m->pulloff_N(), -2.0 * pi * in.work_J_per_m2 * in.radius_m);
  // Curve and inverses agree in SI.
  const ContactPoint p = m->at_load(1e-8);
  EXPECT_NEAR(m->at_contact_radius(p.contact_radius_m).load_N, 1e-8, 1e-17);
  const ContactPoint q = m->at_penetration(p.penetration_m);
  EXPECT_NEAR(q.load_N, 1e-8, 1e-17);
}

TEST(Contact, ZeroWorkOfAdhesionIsHertzForEveryModel) {
  ContactInputs in = si_si();
  in.work_J_per_m2 = 0;
  const auto hertz = make_contact_model(ContactModelKind::hertz, in);
  for (auto kind : {ContactModelKind::dmt, ContactModelKind::jkr, ContactModelKind::md}) {
    const auto m = make_contact_model(kind, in);
    EXPECT_EQ(m->pulloff_N(), 0.0);
    EXPECT_NEAR(m->at_penetration(1e-9).load_N, hertz->at_penetration(1e-9).load_N, 1e-20);
  }
}

TEST(Contact, StiffnessIsTheSlopeOfTheCurve) {
  // dP/d delta from each model against a central difference of its own
  // curve in the contact radius (step 1e-6 a: truncation ~1e-12, rounding
  // ~1e-9 relative; tolerance 1e-6).
  ContactInputs in = si_si();
  for (auto kind : {ContactModelKind::hertz, ContactModelKind::dmt, ContactModelKind::jkr, ContactModelKind::md}) {
    const auto m = make_contact_model(kind, in);
    for (double a : {0.7e-9, 1.5e-9, 3e-9, 6e-9}) {
      const double e = 1e-6 * a;
      const ContactPoint lo = m->at_contact_radius(a - e), hi = m->at_contact_radius(a + e);
      const double fd = (hi.load_N - lo.load_N) / (hi.penetration_m - lo.penetration_m);
      EXPECT_NEAR(m->at_contact_radius(a).stiffness_N_per_m, fd, 1e-6 * std::abs(fd)) << m->name() << " a " << a;
    }
    // Displacement control reports the same slope.
    const ContactPoint p = m->at_penetration(0.3e-9);
    EXPECT_NEAR(p.stiffness_N_per_m, m->at_contact_radius(p.contact_radius_m).stiffness_N_per_m,
                1e-6 * p.stiffness_N_per_m);
    EXPECT_GT(p.stiffness_N_per_m, 0);
  }
  // Hertz sphere: dP/d delta = 2 E* a.
  const auto hertz = make_contact_model(ContactModelKind::hertz, in);
  EXPECT_NEAR(hertz->at_penetration(1e-9).stiffness_N_per_m,
              2 * in.reduced_modulus_Pa * std::sqrt(in.radius_m * 1e-9), 1e-6);
}

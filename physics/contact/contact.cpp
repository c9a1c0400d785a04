// The four contact models behind ContactModel (thesis Eq. 6.11-6.17 with
// ERRATA). DMT, JKR and MD are written in Maugis' dimensionless variables
// (A, Pbar, Dbar; units in maugis_units()) and converted at the boundary.
#include "physics/contact/contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "physics/contact/contact_md.hpp"
#include "physics/core/error.hpp"
#include "physics/numerics/roots.hpp"

namespace telenano::physics {

namespace {
constexpr double pi = std::numbers::pi;
// Dimensionless slack at the pull-off and separation points, so that a value
// that went through SI and back (rounding) still finds its point.
constexpr double kRoundoff = 1e-12;
}

double reduced_modulus_Pa(double E1_Pa, double nu1, double E2_Pa, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / E1_Pa + (1 - nu2 * nu2) / E2_Pa);
}

double md_sigma0_Pa(double work_J_per_m2, double z0_m, Sigma0Convention convention) {
  // ERRATA: the thesis prints 1.03/a0; the stress is 1.03 w/z0.
  const double factor = convention == Sigma0Convention::thesis ? 1.03 : 16.0 / (9.0 * std::sqrt(3.0));
  return factor * work_J_per_m2 / z0_m;
}

double tabor_mu(double radius_m, double work_J_per_m2, double reduced_modulus_Pa, double z0_m) {
  return std::cbrt(radius_m * work_J_per_m2 * work_J_per_m2 /
                   (reduced_modulus_Pa * reduced_modulus_Pa * z0_m * z0_m * z0_m));
}

double maugis_lambda(double radius_m, double work_J_per_m2, double reduced_modulus_Pa, double z0_m,
                     Sigma0Convention convention) {
  if (work_J_per_m2 <= 0) return 0.0;
  const double K = K_from_reduced_modulus_Pa(reduced_modulus_Pa);
  return 2 * md_sigma0_Pa(work_J_per_m2, z0_m, convention) * std::cbrt(radius_m / (pi * work_J_per_m2 * K * K));
}

ContactInputs contact_inputs(const Params& p) {
  ContactInputs in;
  in.radius_m = p.tip.radius_m;
  in.reduced_modulus_Pa =
      reduced_modulus_Pa(p.tip.youngs_modulus_Pa, p.tip.poisson_ratio, p.sample.youngs_modulus_Pa, p.sample.poisson_ratio);
  in.work_J_per_m2 = p.interaction.work_of_adhesion_J_per_m2;
  in.z0_m = p.interaction.md_z0_m;
  in.sigma0 = p.interaction.md_sigma0;
  in.shape = p.tip.shape;
  in.half_angle_rad = p.tip.half_angle_deg * pi / 180.0;
  return in;
}

MaugisUnits maugis_units(const ContactInputs& in) {
  const double K = K_from_reduced_modulus_Pa(in.reduced_modulus_Pa);
  const double w = in.work_J_per_m2, R = in.radius_m;
  return {std::cbrt(pi * w * R * R / K), pi * w * R, std::cbrt(pi * pi * w * w * R / (K * K))};
}

const char* contact_model_name(ContactModelKind kind) {
  switch (kind) {
    case ContactModelKind::hertz: return "hertz";
    case ContactModelKind::dmt: return "dmt";
    case ContactModelKind::jkr: return "jkr";
    case ContactModelKind::md: return "md";
  }
  return "?";
}

const char* ContactModel::name() const { return contact_model_name(kind()); }

double ContactModel::tabor_mu() const {
  return physics::tabor_mu(in_.radius_m, in_.work_J_per_m2, in_.reduced_modulus_Pa, in_.z0_m);
}
double ContactModel::maugis_lambda() const {
  return physics::maugis_lambda(in_.radius_m, in_.work_J_per_m2, in_.reduced_modulus_Pa, in_.z0_m, in_.sigma0);
}

std::vector<ContactPoint> ContactModel::curve(int n, double a_max_m) const {
  std::vector<ContactPoint> out;
  const double denom = std::max(1, n - 1);
  for (int i = 0; i < n; ++i) {
    if (in_.shape == ContactGeometry::flat_punch)  // constant radius: sample the penetration up to a_max/10
      out.push_back(at_penetration(0.1 * a_max_m * i / denom));
    else
      out.push_back(at_contact_radius(a_max_m * i / denom));
  }
  return out;
}

double ContactModel::default_curve_radius_m() const {
  if (in_.work_J_per_m2 > 0) return 3 * maugis_units(in_).a_m;
  return 0.1 * in_.radius_m;
}

namespace {

ContactPoint detached() { return ContactPoint{}; }

// ------------------------------------------------------------------ Hertz
// Eq. 6.11 with K = 2E*/m_geometry: sphere a = sqrt(R delta), P = (4/3) E* a^3/R;
// cone (ERRATA) a = (2/pi) tan(psi) delta, P = (2/pi) E* tan(psi) delta^2;
// flat punch a = R, P = 2 E* R delta.
class Hertz final : public ContactModel {
 public:
  explicit Hertz(const ContactInputs& in) : ContactModel(in) {
    pulloff_ = zero_load_ = fixed_grip_ = Hertz::at_penetration(0.0);  // a = 0 (the punch: a = R)
  }
  ContactModelKind kind() const override { return ContactModelKind::hertz; }

  ContactPoint at_contact_radius(double a) const override {
    const double E = in_.reduced_modulus_Pa, R = in_.radius_m, tan_psi = std::tan(in_.half_angle_rad);
    switch (in_.shape) {
      case ContactGeometry::sphere: return {a, 4.0 / 3.0 * E * a * a * a / R, a * a / R, true, 2 * E * a};
      case ContactGeometry::cone: {
        const double delta = pi / 2 * a / tan_psi;
        return {a, 2 / pi * E * tan_psi * delta * delta, delta, true, 4 / pi * E * tan_psi * delta};
      }
      case ContactGeometry::flat_punch: return {R, 0.0, 0.0, true, 2 * E * R};
    }
    return {};
  }
  ContactPoint at_penetration(double delta) const override {
    if (delta < 0) return detached();
    const double E = in_.reduced_modulus_Pa, R = in_.radius_m, tan_psi = std::tan(in_.half_angle_rad);
    switch (in_.shape) {
      case ContactGeometry::sphere: return at_contact_radius(std::sqrt(R * delta));
      case ContactGeometry::cone: return at_contact_radius(2 / pi * tan_psi * delta);
      case ContactGeometry::flat_punch: return {R, 2 * E * R * delta, delta, true, 2 * E * R};
    }
    return {};
  }
  ContactPoint at_load(double P) const override {
    if (P < 0) return detached();
    const double E = in_.reduced_modulus_Pa, R = in_.radius_m, tan_psi = std::tan(in_.half_angle_rad);
    switch (in_.shape) {
      case ContactGeometry::sphere: return at_contact_radius(std::cbrt(3 * P * R / (4 * E)));
      case ContactGeometry::cone: return at_penetration(std::sqrt(pi * P / (2 * E * tan_psi)));
      case ContactGeometry::flat_punch: return at_penetration(P / (2 * E * R));
    }
    return {};
  }
};

// An adhesive sphere model written in Maugis' units (w > 0), or Hertz (w = 0).
class Adhesive : public ContactModel {
 protected:
  explicit Adhesive(const ContactInputs& in) : ContactModel(in), u_(maugis_units(in)), hertz_(in) {}
  // A dimensionless point (and its slope dPbar/dDbar) in SI.
  ContactPoint to_si(double A, double P, double D, double dP_dD) const {
    return {A * u_.a_m, P * u_.P_N, D * u_.delta_m, true, dP_dD * u_.P_N / u_.delta_m};
  }
  bool elastic_only() const { return in_.work_J_per_m2 <= 0; }
  MaugisUnits u_;
  Hertz hertz_;
};

// ------------------------------------------------------------------ DMT
// Eq. 6.15: P = K a^3/R - 2 pi w R, delta = a^2/R; Pbar = A^3 - 2, Dbar = A^2.
class Dmt final : public Adhesive {
 public:
  explicit Dmt(const ContactInputs& in) : Adhesive(in) {
    if (elastic_only()) {
      pulloff_ = zero_load_ = fixed_grip_ = hertz_.at_load(0);
      return;
    }
    pulloff_ = fixed_grip_ = point(0);
    zero_load_ = point(std::cbrt(2.0));
  }
  ContactModelKind kind() const override { return ContactModelKind::dmt; }
  // Pbar = A^3 - 2, Dbar = A^2, dPbar/dDbar = 3A/2 (i.e. dP/d delta = 2 E* a).
  ContactPoint point(double A) const { return to_si(A, A * A * A - 2, A * A, 1.5 * A); }
  ContactPoint at_contact_radius(double a) const override {
    if (elastic_only()) return hertz_.at_contact_radius(a);
    return point(a / u_.a_m);
  }
  ContactPoint at_penetration(double delta) const override {
    if (elastic_only()) return hertz_.at_penetration(delta);
    if (delta < 0) return detached();
    return at_contact_radius(u_.a_m * std::sqrt(delta / u_.delta_m));
  }
  ContactPoint at_load(double P) const override {
    if (elastic_only()) return hertz_.at_load(P);
    const double Pbar = std::max(P / u_.P_N, -2.0);
    if (P / u_.P_N < -2 - kRoundoff) return detached();
    return at_contact_radius(u_.a_m * std::cbrt(Pbar + 2));
  }
};

// ------------------------------------------------------------------ JKR
// Eq. 6.16 with ERRATA (6 pi): P = K a^3/R - sqrt(6 pi w K a^3),
// delta = a^2/R - (2/3) sqrt(6 pi w a/K); Pbar = A^3 - sqrt(6 A^3),
// Dbar = A^2 - (2/3) sqrt(6 A). Inverse (printed form is right):
// a^3 = R/K (P + 3 pi w R + sqrt(6 pi w R P + (3 pi w R)^2)).
class Jkr final : public Adhesive {
 public:
  explicit Jkr(const ContactInputs& in) : Adhesive(in) {
    if (elastic_only()) {
      pulloff_ = zero_load_ = fixed_grip_ = hertz_.at_load(0);
      return;
    }
    pulloff_ = point(std::cbrt(1.5));        // dPbar/dA = 0: A^3 = 3/2, Pbar = -3/2
    zero_load_ = point(std::cbrt(6.0));      // Pbar = 0: A^3 = 6
    fixed_grip_ = point(std::cbrt(1 / 6.0)); // dDbar/dA = 0: A^3 = 1/6, Pbar = -5/6
  }
  ContactModelKind kind() const override { return ContactModelKind::jkr; }
  ContactPoint at_contact_radius(double a) const override {
    if (elastic_only()) return hertz_.at_contact_radius(a);
    return point(a / u_.a_m);
  }
  ContactPoint at_penetration(double delta) const override {
    if (elastic_only()) return hertz_.at_penetration(delta);
    const double A_f = std::cbrt(1 / 6.0), D_f = dbar(A_f);
    double D = delta / u_.delta_m;
    if (D < D_f - kRoundoff) return detached();
    if (D <= D_f) return point(A_f);  // the separation point itself (within rounding)
    // Dbar(A) increases for A > A_f; bracket [A_f, A_hi] and solve.
    double A_hi = std::max(2 * A_f, std::sqrt(std::max(D, 0.0)) + 2);
    while (dbar(A_hi) < D) A_hi *= 2;
    auto f = [&](double A) { return std::pair<double, double>{dbar(A) - D, 2 * A - std::sqrt(6.0 / A) / 3}; };
    return point(bracketed_newton<double>(f, A_f, A_hi));
  }
  ContactPoint at_load(double P) const override {
    if (elastic_only()) return hertz_.at_load(P);
    const double Pbar = std::max(P / u_.P_N, -1.5);
    if (P / u_.P_N < -1.5 - kRoundoff) return detached();
    // a^3 = R/K (P + 3 pi w R + sqrt(6 pi w R P + (3 pi w R)^2)) -> A^3 = Pbar + 3 + sqrt(6 Pbar + 9)
    return point(std::cbrt(Pbar + 3 + std::sqrt(std::max(0.0, 6 * Pbar + 9))));
  }

 private:
  static double dbar(double A) { return A * A - 2.0 / 3.0 * std::sqrt(6 * A); }
  // dPbar/dDbar = (3A^2 - (3/2) sqrt(6A)) / (2A - sqrt(6/A)/3) = 4.5 A near A = 0.
  ContactPoint point(double A) const {
    const double slope = A > 0 ? (3 * A * A - 1.5 * std::sqrt(6 * A)) / (2 * A - std::sqrt(6 / A) / 3) : 0.0;
    return to_si(A, A * A * A - std::sqrt(6 * A * A * A), dbar(A), slope);
  }
};

// ------------------------------------------------------------------ MD
// Eq. 6.17 as corrected in ERRATA, solved by md::Solver (contact_md.hpp).
class MaugisDugdale final : public Adhesive {
 public:
  explicit MaugisDugdale(const ContactInputs& in) : Adhesive(in) {
    if (elastic_only()) {
      pulloff_ = zero_load_ = fixed_grip_ = hertz_.at_load(0);
      return;
    }
    solver_.emplace(maugis_lambda());
    pulloff_ = si(solver_->pulloff());
    zero_load_ = si(solver_->zero_load());
    fixed_grip_ = si(solver_->fixed_grip());
  }
  ContactModelKind kind() const override { return ContactModelKind::md; }
  ContactPoint at_contact_radius(double a) const override {
    if (elastic_only()) return hertz_.at_contact_radius(a);
    return si(solver_->at_A(a / u_.a_m));
  }
  ContactPoint at_penetration(double delta) const override {
    if (elastic_only()) return hertz_.at_penetration(delta);
    md::Point<double> p;
    if (!solver_->at_penetration(delta / u_.delta_m, p)) return detached();
    return si(p);
  }
  ContactPoint at_load(double P) const override {
    if (elastic_only()) return hertz_.at_load(P);
    md::Point<double> p;
    if (!solver_->at_load(P / u_.P_N, p)) return detached();
    return si(p);
  }

 private:
  ContactPoint si(const md::Point<double>& p) const { return to_si(p.A, p.P, p.D, p.dP_dD); }
  std::optional<md::Solver<double>> solver_;
};

void check_inputs(ContactModelKind kind, const ContactInputs& in) {
  auto bad = [](const std::string& what) { throw InputError("contact model: " + what); };
  if (!(in.radius_m > 0)) bad("radius must be > 0, got " + std::to_string(in.radius_m));
  if (!(in.reduced_modulus_Pa > 0)) bad("reduced modulus E* must be > 0, got " + std::to_string(in.reduced_modulus_Pa));
  if (!(in.work_J_per_m2 >= 0)) bad("work of adhesion must be >= 0, got " + std::to_string(in.work_J_per_m2));
  if (!(in.z0_m > 0)) bad("z0 must be > 0, got " + std::to_string(in.z0_m));
  if (kind != ContactModelKind::hertz && in.shape != ContactGeometry::sphere)
    bad(std::string(contact_model_name(kind)) + " is a sphere model (tip_shape must be sphere)");
  if (in.shape == ContactGeometry::cone && !(in.half_angle_rad > 0 && in.half_angle_rad < pi / 2))
    bad("cone half angle must be in (0, 90) deg");
}

}  // namespace

std::unique_ptr<ContactModel> make_contact_model(ContactModelKind kind, const ContactInputs& in) {
  check_inputs(kind, in);
  switch (kind) {
    case ContactModelKind::hertz: return std::make_unique<Hertz>(in);
    case ContactModelKind::dmt: return std::make_unique<Dmt>(in);
    case ContactModelKind::jkr: return std::make_unique<Jkr>(in);
    case ContactModelKind::md: return std::make_unique<MaugisDugdale>(in);
  }
  throw InputError("contact model: unknown kind");
}

}  // namespace telenano::physics

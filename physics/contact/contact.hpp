// Contact mechanics of a tip on an elastic flat (thesis Sec. 6.4, ERRATA):
// Hertz (sphere, cone, flat punch), DMT, JKR and Maugis-Dugdale behind one
// interface: load P <-> contact radius a <-> penetration delta, the pull-off
// force under load control, the contact radius at zero load and at pull-off,
// Tabor's mu and Maugis' lambda.
//
// Conventions (ERRATA): P > 0 is compressive; reduced_modulus_Pa is E*
// (1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2) and K_Pa is 4E*/3 -- two names, never
// mixed. All values SI; the MD solver works in Maugis' dimensionless
// variables internally (physics/contact/contact_md.hpp) and converts at its boundary.
//
// Real-time use: build the model once (MD solves its pull-off at
// construction); at_penetration()/at_load() do not allocate. For 1 kHz and
// faster, physics/contact/contact_md_table.hpp is the tabulated MD fast path.
#pragma once

#include <memory>
#include <vector>

#include "physics/params/params.hpp"

namespace telenano::physics {

// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
double reduced_modulus_Pa(double E1_Pa, double nu1, double E2_Pa, double nu2);
// K = 4 E*/3 (Eq. 6.11 with m = 3/2; ERRATA).
inline double K_from_reduced_modulus_Pa(double reduced_modulus_Pa) { return 4.0 * reduced_modulus_Pa / 3.0; }

// sigma0 of the Dugdale zone (ERRATA): 1.03 w/z0 or 16 w/(9 sqrt(3) z0).
double md_sigma0_Pa(double work_J_per_m2, double z0_m, Sigma0Convention convention);
// Tabor mu = (R w^2 / (E*^2 z0^3))^(1/3).
double tabor_mu(double radius_m, double work_J_per_m2, double reduced_modulus_Pa, double z0_m);
// Maugis lambda = 2 sigma0 (R / (pi w K^2))^(1/3) (ERRATA).
double maugis_lambda(double radius_m, double work_J_per_m2, double reduced_modulus_Pa, double z0_m,
                     Sigma0Convention convention);

struct ContactInputs {
  double radius_m = 0;                // R (sphere), punch radius (flat punch)
  double reduced_modulus_Pa = 0;      // E*
  double work_J_per_m2 = 0;           // w (0: every model reduces to Hertz)
  double z0_m = 1.98e-10;             // z0 (MD sigma0, Tabor mu)
  Sigma0Convention sigma0 = Sigma0Convention::thesis;
  ContactGeometry shape = ContactGeometry::sphere;  // Hertz only; DMT/JKR/MD are sphere models
  double half_angle_rad = 0.3490658503988659;  // cone half angle psi (20 deg)
};
// Tip against the sample of a parameter set.
ContactInputs contact_inputs(const Params& p);

// The dimensionless units of Maugis (ERRATA): a = A a_unit, P = Pbar P_unit,
// delta = Dbar delta_unit with a_unit = (pi w R^2/K)^(1/3), P_unit = pi w R,
// delta_unit = (pi^2 w^2 R/K^2)^(1/3).
struct MaugisUnits {
  double a_m = 0, P_N = 0, delta_m = 0;
};
MaugisUnits maugis_units(const ContactInputs& in);

struct ContactPoint {
  double contact_radius_m = 0;
  double load_N = 0;
  double penetration_m = 0;
  bool in_contact = false;  // false: detached (below pull-off / separation)
  // Contact stiffness dP/d delta along the curve (closed forms; MD from the
  // solver's derivatives). +inf at the fixed-grip separation (d delta/da = 0),
  // negative on the branch that is unstable under fixed grips.
  double stiffness_N_per_m = 0;
};

class ContactModel {
 public:
  virtual ~ContactModel() = default;
  virtual ContactModelKind kind() const = 0;
  const char* name() const;  // "hertz", "dmt", "jkr", "md"
  const ContactInputs& inputs() const { return in_; }

  double reduced_modulus_Pa() const { return in_.reduced_modulus_Pa; }
  double K_Pa() const { return K_from_reduced_modulus_Pa(in_.reduced_modulus_Pa); }
  double tabor_mu() const;
  double maugis_lambda() const;

  // The model's curve at contact radius a >= 0 (both branches; for the flat
  // punch a must be its radius and the point is at zero penetration).
  virtual ContactPoint at_contact_radius(double a_m) const = 0;
  // Displacement control: the equilibrium for penetration delta on the
  // branch that is stable under fixed grips (d delta/da > 0). Detached
  // (in_contact = false, zero load) below min_penetration_m().
  virtual ContactPoint at_penetration(double delta_m) const = 0;
  // Load control: the stable branch (dP/da > 0) for P >= pulloff_N();
  // detached below it.
  virtual ContactPoint at_load(double P_N) const = 0;

  // Pull-off force under load control (the minimum of P along the curve, <= 0).
  double pulloff_N() const { return pulloff_.load_N; }
  double contact_radius_at_pulloff_m() const { return pulloff_.contact_radius_m; }
  double penetration_at_pulloff_m() const { return pulloff_.penetration_m; }
  double contact_radius_zero_load_m() const { return zero_load_.contact_radius_m; }
  // Separation under fixed grips: the smallest penetration on the stable
  // branch (the minimum of delta along the curve) and its load.
  double min_penetration_m() const { return fixed_grip_.penetration_m; }
  double load_at_min_penetration_N() const { return fixed_grip_.load_N; }

  // n points of the curve for contact radius in [0, a_max] (a table/plot).
  std::vector<ContactPoint> curve(int n, double a_max_m) const;
  // A plotting range: 3 a_unit, or R/10 when w = 0.
  double default_curve_radius_m() const;

 protected:
  explicit ContactModel(const ContactInputs& in) : in_(in) {}
  ContactInputs in_;
  ContactPoint pulloff_, zero_load_, fixed_grip_;  // filled by each model's constructor
};

// InputError when the inputs are out of their physical range (R, E* <= 0,
// w < 0) or the model does not support the shape (DMT/JKR/MD need a sphere).
std::unique_ptr<ContactModel> make_contact_model(ContactModelKind kind, const ContactInputs& in);
const char* contact_model_name(ContactModelKind kind);

}  // namespace telenano::physics

// The parameter schema: every key of a parameter set, with its group, unit,
// bounds, doc and default. Rows are resolved top to bottom, so a derived
// default may use any key above it. Defaults are the thesis' rig (Ch. 3,
// Sec. 5.1.1, Table 6.2) unless the doc says "assumption".
#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/forces/surface_forces.hpp"
#include "physics/params/params.hpp"

namespace telenano::physics {

namespace {

constexpr double inf = 1e300;

// Derived defaults (documented in docs/physics.md, "Parameters").
double derive_kelvin(const Params& p) { return kelvin_radius_m(p.environment.humidity_percent / 100.0); }
double derive_film(const Params& p) { return 0.5 * p.environment.meniscus_formation_distance_m; }
double derive_break(const Params& p) {
  // The meniscus stretches on retraction until its force (Eq. 6.5) has
  // decayed to zero at D = 2 r1, i.e. h = 2e + 2 r1; never before it formed.
  const auto& e = p.environment;
  return std::max(e.meniscus_formation_distance_m, 2 * e.liquid_film_thickness_m + 2 * e.kelvin_radius_m);
}
double derive_work(const Params& p) { return 2 * p.environment.liquid_surface_tension_J_per_m2; }
double derive_z0(const Params& p) { return p.interaction.interatomic_distance_m; }
double derive_area(const Params& p) {
  return 4 * std::numbers::pi * p.tip.radius_m * p.environment.kelvin_radius_m;  // S = 4 pi R r1 (Sec. 6.3.3)
}
double derive_threshold(const Params& p) { return p.interaction.interatomic_distance_m; }
double derive_force_curve_start(const Params& p) {
  // Start (and end) beyond every surface force that has a range: 20 nm, or
  // 1.5 times where the meniscus forms or breaks.
  const auto& e = p.environment;
  return std::max({20e-9, 1.5 * e.meniscus_formation_distance_m, 1.5 * e.meniscus_break_distance_m});
}

}  // namespace

#define TN_GETSET(FIELD) \
  [](Params& p, double v) { p.FIELD = v; }, [](const Params& p) -> double { return p.FIELD; }
#define TN_REQ(FIELD, KEY, GROUP, UNIT, MIN, MAX, DOC) \
  ParamSpec{KEY, GROUP, UNIT, DOC, MIN, MAX, ParamNeed::required, 0.0, "", nullptr, {}, TN_GETSET(FIELD)}
#define TN_DEF(FIELD, KEY, GROUP, UNIT, MIN, MAX, DEFAULT, DOC) \
  ParamSpec{KEY, GROUP, UNIT, DOC, MIN, MAX, ParamNeed::defaulted, DEFAULT, "", nullptr, {}, TN_GETSET(FIELD)}
#define TN_DER(FIELD, KEY, GROUP, UNIT, MIN, MAX, DERIVED_DOC, DERIVE, DOC) \
  ParamSpec{KEY, GROUP, UNIT, DOC, MIN, MAX, ParamNeed::derived, 0.0, DERIVED_DOC, DERIVE, {}, TN_GETSET(FIELD)}
#define TN_CHOICE(FIELD, ENUM, KEY, GROUP, DEFAULT_INDEX, DOC, ...)                          \
  ParamSpec{KEY, GROUP, "", DOC, 0, 0, ParamNeed::defaulted, DEFAULT_INDEX, "", nullptr, {__VA_ARGS__}, \
            [](Params& p, double v) { p.FIELD = static_cast<ENUM>(static_cast<int>(v)); },             \
            [](const Params& p) -> double { return static_cast<double>(static_cast<int>(p.FIELD)); }}

const std::vector<ParamSpec>& param_schema() {
  static const std::vector<ParamSpec> schema = {
      // ------------------------------------------------------------ tip
      TN_REQ(tip.radius_m, "tip_radius_m", "tip", "m", 1e-10, 1e-4, "tip apex radius R_t (R_c)"),
      TN_REQ(tip.youngs_modulus_Pa, "tip_youngs_modulus_Pa", "tip", "Pa", 1e6, 2e12, "tip Young's modulus E_t"),
      TN_REQ(tip.poisson_ratio, "tip_poisson_ratio", "tip", "1", -0.99, 0.5, "tip Poisson ratio nu_t"),
      TN_CHOICE(tip.shape, ContactGeometry, "tip_shape", "tip", 0,
                "tip geometry for the Hertz model (Eq. 6.11-6.13); the adhesive models assume a sphere", "sphere",
                "cone", "flat-punch"),
      TN_DEF(tip.half_angle_deg, "tip_half_angle_deg", "tip", "deg", 1, 89, 20,
             "cone half angle psi (Eq. 6.13); default 20 deg is an assumption"),
      // ------------------------------------------------------------ sample
      TN_REQ(sample.youngs_modulus_Pa, "sample_youngs_modulus_Pa", "sample", "Pa", 1e3, 2e12,
             "sample (substrate) Young's modulus E_s"),
      TN_REQ(sample.poisson_ratio, "sample_poisson_ratio", "sample", "1", -0.99, 0.5, "sample Poisson ratio nu_s"),
      TN_DEF(sample.roughness_m, "sample_roughness_m", "sample", "m", 0, 1e-6, 0,
             "peak-to-peak roughness b reducing the van der Waals force (Eq. 6.3)"),
      TN_DEF(sample.viscosity_Pa_s, "sample_viscosity_Pa_s", "sample", "Pa s", 0, 1e9, 0,
             "sample viscosity tau_s of the contact damping B0^s (Eq. 3.6)"),
      TN_DEF(sample.layer_thickness_m, "sample_layer_thickness_m", "sample", "m", 1e-9, 1, 1e-6,
             "sample thickness L_s of the contact damping B0^s (Eq. 3.6); assumption"),
      // ------------------------------------------------------------ environment
      TN_DEF(environment.humidity_percent, "humidity_percent", "environment", "%", 0, 99, 40,
             "relative humidity P/P_s (40 % as in Sec. 6.7.1)"),
      TN_DEF(environment.liquid_surface_tension_J_per_m2, "liquid_surface_tension_J_per_m2", "environment", "J/m^2",
             0, 1, 0.072, "liquid (water) surface energy gamma_L; 0 switches the capillary force off"),
      TN_DER(environment.kelvin_radius_m, "kelvin_radius_m", "environment", "m", 0, 1e-6,
             "-0.54 nm / ln(humidity_percent/100) (Kelvin, natural log; ERRATA)", derive_kelvin,
             "meniscus radius r1 (Eq. 6.5)"),
      TN_DEF(environment.meniscus_formation_distance_m, "meniscus_formation_distance_m", "environment", "m", 0,
             1e-6, 10e-9, "L_l: on approach the meniscus forms at h <= L_l (Eq. 6.4, Sec. 6.3.2)"),
      TN_DER(environment.liquid_film_thickness_m, "liquid_film_thickness_m", "environment", "m", 0, 1e-6,
             "meniscus_formation_distance_m / 2 (L_l = 2e, Sec. 6.3.2)", derive_film,
             "liquid layer thickness e; D = h - 2e in Eq. 6.5"),
      TN_DER(environment.meniscus_break_distance_m, "meniscus_break_distance_m", "environment", "m", 0, 1e-5,
             "max(L_l, 2e + 2 r1): the meniscus holds until its force has decayed to zero", derive_break,
             "delta: on retraction the meniscus breaks at h > delta (Sec. 6.3.2)"),
      TN_DEF(environment.liquid_viscosity_Pa_s, "liquid_viscosity_Pa_s", "environment", "Pa s", 0, 1e3, 1e-3,
             "liquid viscosity tau_l of the liquid-layer damping B0^l (Eq. 3.6); water"),
      TN_DEF(environment.temperature_K, "temperature_K", "environment", "K", 1, 1000, 295,
             "temperature T: the cantilever's thermal noise where a slave simulates it (k_B T / k_c, "
             "docs/rig.md); 295 K is an assumption (room temperature)"),
      // ------------------------------------------------------------ interaction
      TN_REQ(interaction.hamaker_J, "hamaker_J", "interaction", "J", 1e-22, 1e-17,
             "combined Hamaker constant H (Sec. 6.3.1; combining rule in surface_forces.hpp)"),
      TN_DEF(interaction.interatomic_distance_m, "interatomic_distance_m", "interaction", "m", 5e-11, 1e-9, 1.98e-10,
             "a0: contact distance where the Lennard-Jones force is zero; sigma = 30^(1/6) a0 (Eq. 3.6, 6.2)"),
      TN_DER(interaction.work_of_adhesion_J_per_m2, "work_of_adhesion_J_per_m2", "interaction", "J/m^2", 0, 10,
             "2 liquid_surface_tension_J_per_m2 (w = 2 gamma, Sec. 6.4.5)", derive_work,
             "work of adhesion w of the contact models (Eq. 6.15-6.17); 0 gives Hertz"),
      TN_DER(interaction.md_z0_m, "md_z0_m", "interaction", "m", 5e-11, 1e-8, "interatomic_distance_m", derive_z0,
             "z0 of the Maugis-Dugdale stress sigma0 and of Tabor's mu"),
      TN_CHOICE(interaction.md_sigma0, Sigma0Convention, "md_sigma0_convention", "interaction", 0,
                "sigma0 = 1.03 w/z0 (thesis) or 16 w/(9 sqrt(3) z0) (johnson-greenwood); ERRATA", "thesis",
                "johnson-greenwood"),
      TN_CHOICE(interaction.vdw_form, VdwForm, "vdw_form", "interaction", 0,
                "van der Waals law: Lennard-Jones form (Eq. 6.2) or inverse square (Eq. 6.1)", "lennard-jones",
                "inverse-square"),
      TN_DEF(interaction.cutoff_m, "surface_force_cutoff_m", "interaction", "m", 1e-9, 1e-5, 100e-9,
             "van der Waals and electrostatic forces are zero beyond this separation (retardation, Sec. 6.3.1)"),
      TN_DEF(interaction.cutoff_width_m, "surface_force_cutoff_width_m", "interaction", "m", 0, 1e-5, 20e-9,
             "width of the smooth (C1) taper that ends at surface_force_cutoff_m"),
      TN_CHOICE(interaction.contact_model, ContactModelKind, "contact_model", "interaction", 3,
                "contact model of the simulator (commands with --model override it)", "hertz", "dmt", "jkr", "md"),
      // ------------------------------------------------------------ electrostatic
      TN_DEF(electrostatic.contact_potential_V, "contact_potential_V", "electrostatic", "V", -100, 100, 0,
             "contact potential difference U (Eq. 6.6)"),
      TN_DER(electrostatic.area_m2, "electrostatic_area_m2", "electrostatic", "m^2", 0, 1e-6,
             "4 pi tip_radius_m kelvin_radius_m (Sec. 6.3.3)", derive_area, "shared area S (Eq. 6.6)"),
      TN_DER(electrostatic.threshold_m, "electrostatic_threshold_m", "electrostatic", "m", 0, 1e-6,
             "interatomic_distance_m", derive_threshold, "h*: the electrostatic force acts for h >= h* (Eq. 6.7)"),
      // ------------------------------------------------------------ cantilever
      TN_DEF(cantilever.stiffness_N_per_m, "cantilever_stiffness_N_per_m", "cantilever", "N/m", 1e-3, 1e4, 8,
             "normal stiffness k_c = k_z (8 N/m: Sec. 6.7.1, 7.5.4)"),
      TN_DEF(cantilever.resonance_Hz, "cantilever_resonance_Hz", "cantilever", "Hz", 1e3, 1e7, 150e3,
             "resonance f_r (150 kHz: Table 6.2); m_c* = k_c / (4 pi^2 f_r^2)"),
      TN_DEF(cantilever.quality_factor, "cantilever_quality_factor", "cantilever", "1", 0.1, 1e6, 100,
             "quality factor Q_c in air (Table 6.2)"),
      TN_DEF(cantilever.tilt_deg, "cantilever_tilt_deg", "cantilever", "deg", 0, 60, 15,
             "tilt alpha of the cantilever (Eq. 6.10, Sec. 7.5.4)"),
      TN_DEF(cantilever.length_x_m, "cantilever_length_x_m", "cantilever", "m", 1e-7, 1e-2, 50e-6,
             "L_x of the compliance matrix (Eq. 3.3; Sec. 7.5.4)"),
      TN_DEF(cantilever.length_y_m, "cantilever_length_y_m", "cantilever", "m", 1e-7, 1e-2, 155e-6,
             "L_y (Eq. 3.3; Sec. 7.5.4)"),
      TN_DEF(cantilever.length_z_m, "cantilever_length_z_m", "cantilever", "m", 1e-7, 1e-2, 6.7e-6,
             "L_z, tip height (Eq. 3.3; 6.7 um in the Sec. 7.5.4 simulations)"),
      TN_DEF(cantilever.thickness_m, "cantilever_thickness_m", "cantilever", "m", 1e-8, 1e-3, 2e-6,
             "thickness t_c (Eq. 3.3); 2 um is an assumption, the thesis gives none"),
      // ------------------------------------------------------------ electronics
      TN_DEF(electronics.sensitivity_m_per_V, "deflection_sensitivity_m_per_V", "electronics", "m/V", 1e-12, 1e-3,
             0.033e-6, "calibration factor S (Eq. 3.2; 0.033 um/V, Sec. 5.1.1)"),
      TN_DEF(electronics.gain_1, "electronics_gain_1", "electronics", "1", 1e-3, 1e6, 100, "amplifier gain G1 (Eq. 3.2)"),
      TN_DEF(electronics.gain_2, "electronics_gain_2", "electronics", "1", 1e-3, 1e6, 100, "amplifier gain G2 (Eq. 3.2)"),
      TN_DEF(electronics.offset_V, "electronics_offset_V", "electronics", "V", -10, 10, 0, "offset voltage V_off (Eq. 3.2)"),
      TN_DEF(electronics.saturation_V, "electronics_saturation_V", "electronics", "V", 0.1, 100, 10,
             "output saturation: -10 S <= zeta <= 10 S (Sec. 5.1.1)"),
      TN_DEF(electronics.noise_pp_V, "deflection_noise_pp_V", "electronics", "V", 0, 10, 0.05,
             "peak-to-peak noise e_c of the deflection signal (50 mV, Sec. 5.1.1)"),
      // ------------------------------------------------------------ stage
      TN_DEF(stage.resonance_x_Hz, "stage_resonance_x_Hz", "stage", "Hz", 1, 1e6, 250, "x-axis resonance (Eq. 3.7)"),
      TN_DEF(stage.resonance_y_Hz, "stage_resonance_y_Hz", "stage", "Hz", 1, 1e6, 250, "y-axis resonance (Eq. 3.7)"),
      TN_DEF(stage.resonance_z_Hz, "stage_resonance_z_Hz", "stage", "Hz", 1, 1e6, 450,
             "z-axis resonance: 450 Hz (Eq. 5.8) by default, 400 Hz in Eq. 3.7 (ERRATA)"),
      TN_DEF(stage.quality_factor, "stage_quality_factor", "stage", "1", 0.1, 1e4, 20, "amplification factor Q (Eq. 3.7, 5.8)"),
      TN_CHOICE(stage.control, StageControl, "stage_control", "stage", 0,
                "closed-loop PI control with the LVDT sensors, or open loop (Sec. 3.5)", "closed-loop", "open-loop"),
      TN_DEF(stage.sensor_resolution_m, "stage_sensor_resolution_m", "stage", "m", 0, 1e-5, 10e-9,
             "closed-loop sensor resolution delta_p (Sec. 3.5, 5.1.1)"),
      TN_DEF(stage.open_loop_resolution_m, "stage_open_loop_resolution_m", "stage", "m", 0, 1e-5, 1e-9,
             "open-loop resolution (Table 3.2, Sec. 5.1.1)"),
      TN_DEF(stage.noise_pp_m, "stage_noise_pp_m", "stage", "m", 0, 1e-5, 20e-9, "peak-to-peak position noise (Sec. 3.5)"),
      TN_DEF(stage.settling_time_xy_s, "stage_settling_time_xy_s", "stage", "s", 1e-5, 10, 25e-3,
             "closed-loop settling time of x and y (Sec. 3.5, Fig. 3.17)"),
      TN_DEF(stage.settling_time_z_s, "stage_settling_time_z_s", "stage", "s", 1e-5, 10, 20e-3,
             "closed-loop settling time of z (Sec. 3.5)"),
      TN_DEF(stage.range_m, "stage_range_m", "stage", "m", 1e-7, 1, 100e-6, "travel of each axis (Sec. 3.5)"),
      TN_DEF(stage.hysteresis_closed_loop_fraction, "stage_hysteresis_closed_loop_fraction", "stage", "1", 0, 0.5,
             0.001, "hysteresis relative to the range, closed loop (< 0.1 %, Table 3.2)"),
      TN_DEF(stage.hysteresis_open_loop_fraction, "stage_hysteresis_open_loop_fraction", "stage", "1", 0, 0.5, 0.04,
             "hysteresis relative to the range, open loop (< 4 %, Table 3.2)"),
      TN_DEF(stage.drift_m_per_s, "stage_drift_m_per_s", "stage", "m/s", 0, 1e-5, 1e-9,
             "open-loop drift rate; 1 nm/s is an assumption, the thesis gives none"),
      TN_DEF(stage.creep_per_decade, "stage_creep_per_decade", "stage", "1", 0, 0.2, 0.01,
             "open-loop creep: fraction of a move added per decade of time after it (assumption, 1-2 % is typical)"),
      // ------------------------------------------------------------ particle
      TN_DEF(particle.radius_m, "particle_radius_m", "particle", "m", 1e-9, 1e-3, 250e-9,
             "particle radius R_a (250 nm: Sec. 6.3.3 example)"),
      TN_DEF(particle.youngs_modulus_Pa, "particle_youngs_modulus_Pa", "particle", "Pa", 1e6, 2e12, 79e9,
             "particle Young's modulus E_a (gold coating; handbook value, assumption)"),
      TN_DEF(particle.poisson_ratio, "particle_poisson_ratio", "particle", "1", -0.99, 0.5, 0.42,
             "particle Poisson ratio nu_a (gold; handbook value, assumption)"),
      TN_DEF(particle.density_kg_per_m3, "particle_density_kg_per_m3", "particle", "kg/m^3", 1, 3e4, 1050,
             "particle density for m_a (polystyrene latex, assumption)"),
      TN_DEF(particle.substrate_contact_potential_V, "particle_substrate_contact_potential_V", "particle", "V", -100,
             100, 0.5, "U between gold-coated particle and Si substrate (0.5 V, Sec. 6.3.3)"),
      TN_DEF(particle.out_of_roundness, "particle_out_of_roundness", "particle", "1", 0, 0.05, 0,
             "epsilon: body-frame radius R_a (1 + epsilon cos 2 phi); 0 is a perfect sphere. A rolling "
             "particle shows it as a sinusoidal deflection (Fig. 7.25c; docs/pushing.md)"),
      // ------------------------------------------------------------ pushing
      TN_DEF(pushing.friction_static_particle_substrate, "friction_static_particle_substrate", "pushing", "1", 0, 10,
             0.3, "mu_as^s (Sec. 7.5.4)"),
      TN_DEF(pushing.friction_static_tip_particle, "friction_static_tip_particle", "pushing", "1", 0, 10, 0.3,
             "mu_ta^s (Sec. 7.5.4)"),
      TN_DEF(pushing.friction_kinetic_particle_substrate, "friction_kinetic_particle_substrate", "pushing", "1", 0,
             10, 0.2, "mu_as^k (Sec. 7.5.4)"),
      TN_DEF(pushing.friction_kinetic_tip_particle, "friction_kinetic_tip_particle", "pushing", "1", 0, 10, 0.2,
             "mu_ta^k (Sec. 7.5.4)"),
      TN_DEF(pushing.speed_m_per_s, "push_speed_m_per_s", "pushing", "m/s", 0, 1e-2, 1e-6,
             "stage speed V = dy_s/dt while pushing (Sec. 7.5.4)"),
      TN_DEF(pushing.contact_angle_deg, "push_contact_angle_deg", "pushing", "deg", 0, 90, 30,
             "tip-particle contact angle beta (Sec. 7.5.4)"),
      TN_CHOICE(pushing.derjaguin_gamma, DerjaguinGammaRule, "derjaguin_surface_tension", "pushing", 0,
                "sphere-sphere capillary force: keep gamma_L (Derjaguin) or halve it as Eq. 7.3 prints (ERRATA)",
                "keep", "halve"),
      TN_DEF(pushing.shear_strength_Pa, "shear_strength_Pa", "pushing", "Pa", 1e3, 1e11, 144e6,
             "kappa, shear strength of the particle-substrate contact: f* = kappa pi a*^2 (Eq. 7.20; "
             "144 MN/m^2 with a water layer, Sec. 7.6.1)"),
      TN_DEF(pushing.slip_weakening_distance_m, "friction_slip_weakening_distance_m", "pushing", "m", 0, 1e-6, 0,
             "d_c: a contact that starts to slip goes from static to kinetic friction over this slip (linear "
             "slip weakening; it heals when it sticks). 0: each contact's own radius a, the slip that renews "
             "the junction (docs/pushing.md)"),
      TN_DEF(pushing.rolling_resistance_fraction, "rolling_resistance_fraction", "pushing", "1", 0, 1, 1,
             "lambda_r: the particle-substrate contact resists rolling up to M_r = lambda_r a (P + A), a its "
             "contact radius, P + A its load with adhesion; 1 is the tip-over limit (docs/pushing.md)"),
      TN_DEF(pushing.direction_deg, "push_direction_deg", "pushing", "deg", -180, 180, 0,
             "phi: direction of the push on the sample from the cantilever axis, counter-clockwise seen from "
             "above (0: along the axis away from the cantilever's base, the thesis' push; 90: across the beam; "
             "docs/pushing.md)"),
      // ------------------------------------------------------------ force curve
      TN_DEF(force_curve.speed_m_per_s, "force_curve_speed_m_per_s", "force_curve", "m/s", 1e-10, 1e-2, 1e-6,
             "base speed of an approach-retract curve (Sec. 7.5.4 moves at about 1-2 um/s)"),
      TN_DER(force_curve.start_gap_m, "force_curve_start_gap_m", "force_curve", "m", 1e-10, 1e-5,
             "max(20 nm, 1.5 L_l, 1.5 delta): beyond the meniscus", derive_force_curve_start,
             "base gap (undeflected tip above the surface) where the curve starts and ends"),
      TN_DEF(force_curve.max_load_N, "force_curve_max_load_N", "force_curve", "N", 1e-12, 1e-5, 50e-9,
             "load at which the approach turns into the retraction (assumption)"),
      TN_DEF(force_curve.step_m, "force_curve_step_m", "force_curve", "m", 1e-14, 1e-8, 5e-12,
             "base step between curve points (quasi-static: jumps are located to 1e-15 m regardless)"),
  };
  return schema;
}

#undef TN_GETSET
#undef TN_REQ
#undef TN_DEF
#undef TN_DER
#undef TN_CHOICE

const ParamSpec* find_param(std::string_view key) {
  for (const auto& s : param_schema())
    if (key == s.key) return &s;
  return nullptr;
}

}  // namespace telenano::physics

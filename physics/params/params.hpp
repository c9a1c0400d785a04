// Parameters as data (DESIGN.md "Parameters", issue 3): one complete set of
// physical parameters for the Nano Simulator, grouped (tip, sample,
// interaction, environment, electrostatic, cantilever, electronics, stage,
// particle, pushing). Every value has a key with its unit in the name, a doc
// line, bounds and either "required" or a documented default (a constant or
// derived from other values, e.g. the Kelvin radius from the humidity).
//
// Files: assets/params/<preset>.json
//   {"preset": "thesis-6.3.4", "source": "...", "errata": ["..."],
//    "notes": ["..."], "values": {"tip_radius_m": 30e-9, ...}}
// The loader rejects unknown keys, missing required keys and out-of-range
// values with ONE line naming the file, the key, the value and the range.
// The schema (physics/params/params_schema.cpp) is the single list of keys; adding a
// parameter is one row there plus its field here.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "physics/core/json.hpp"

namespace telenano::physics {

enum class ContactGeometry { sphere, cone, flat_punch };
enum class ContactModelKind { hertz, dmt, jkr, md };
// Maugis-Dugdale cohesive stress sigma0 (ERRATA "Maugis-Dugdale"):
// thesis: sigma0 = 1.03 w/z0; johnson_greenwood: sigma0 = 16 w/(9 sqrt(3) z0).
enum class Sigma0Convention { thesis, johnson_greenwood };
// Van der Waals law: Lennard-Jones form (Eq. 6.2) or the bare sphere-flat
// inverse-square law (Eq. 6.1).
enum class VdwForm { lennard_jones, inverse_square };
enum class StageControl { closed_loop, open_loop };
// Eq. 7.3 "gamma_L -> gamma_L/2" is not part of the Derjaguin approximation
// (ERRATA); `keep` leaves gamma_L, `halve` reproduces the thesis' Eq. 7.5.
enum class DerjaguinGammaRule { keep, halve };

struct TipParams {
  double radius_m = 0;             // R_t (R_c): apex radius
  double youngs_modulus_Pa = 0;    // E_t
  double poisson_ratio = 0;        // nu_t
  ContactGeometry shape = ContactGeometry::sphere;
  double half_angle_deg = 20;      // psi, cone half angle (Eq. 6.13)
};

struct SampleParams {
  double youngs_modulus_Pa = 0;    // E_s
  double poisson_ratio = 0;        // nu_s
  double roughness_m = 0;          // b, peak-to-peak roughness (Eq. 6.3)
  double viscosity_Pa_s = 0;       // tau_s, sample damping (Eq. 3.6)
  double layer_thickness_m = 0;    // L_s, sample thickness (Eq. 3.6)
};

struct InteractionParams {
  double hamaker_J = 0;                  // H (combined, Sec. 6.3.1)
  double interatomic_distance_m = 0;     // a0: contact distance, sigma = 30^(1/6) a0
  double work_of_adhesion_J_per_m2 = 0;  // w
  double md_z0_m = 0;                    // z0 of sigma0 (Maugis-Dugdale)
  Sigma0Convention md_sigma0 = Sigma0Convention::thesis;
  VdwForm vdw_form = VdwForm::lennard_jones;
  double cutoff_m = 0;                   // surface forces vanish beyond (retardation)
  double cutoff_width_m = 0;             // smooth taper width below the cut-off
  ContactModelKind contact_model = ContactModelKind::md;
};

struct EnvironmentParams {
  double humidity_percent = 0;                // P/P_s in percent
  double liquid_surface_tension_J_per_m2 = 0; // gamma_L
  double kelvin_radius_m = 0;                 // r1 (Kelvin, natural log)
  double meniscus_formation_distance_m = 0;   // L_l: meniscus forms at h <= L_l on approach
  double liquid_film_thickness_m = 0;         // e (D = h - 2e in Eq. 6.5)
  double meniscus_break_distance_m = 0;       // delta: meniscus breaks at h > delta on retraction
  double liquid_viscosity_Pa_s = 0;           // tau_l, liquid-layer damping (Eq. 3.6)
  double temperature_K = 0;                   // T of the cantilever's thermal noise
};

struct ElectrostaticParams {
  double contact_potential_V = 0;  // U (Eq. 6.6)
  double area_m2 = 0;              // S, shared area (Eq. 6.6)
  double threshold_m = 0;          // h*, electrostatic force only for h >= h* (Eq. 6.7)
};

struct CantileverParams {
  double stiffness_N_per_m = 0;  // k_c (= k_z)
  double resonance_Hz = 0;       // f_r
  double quality_factor = 0;     // Q_c
  double tilt_deg = 0;           // alpha
  double length_x_m = 0;         // L_x (Eq. 3.3)
  double length_y_m = 0;         // L_y
  double length_z_m = 0;         // L_z (tip height)
  double thickness_m = 0;        // t_c
};

struct ElectronicsParams {
  double sensitivity_m_per_V = 0;  // S (Eq. 3.2, Fig. 3.5)
  double gain_1 = 0;               // G1
  double gain_2 = 0;               // G2
  double offset_V = 0;             // V_off
  double saturation_V = 0;         // output limited to +-saturation
  double noise_pp_V = 0;           // e_c, peak-to-peak noise (Sec. 5.1.1)
};

struct StageParams {
  double resonance_x_Hz = 0;        // Eq. 3.7
  double resonance_y_Hz = 0;
  double resonance_z_Hz = 0;        // 400 Hz (Eq. 3.7) or 450 Hz (Eq. 5.8): see the preset
  double quality_factor = 0;        // Q
  StageControl control = StageControl::closed_loop;
  double sensor_resolution_m = 0;   // closed loop
  double open_loop_resolution_m = 0;
  double noise_pp_m = 0;
  double settling_time_xy_s = 0;
  double settling_time_z_s = 0;
  double range_m = 0;
  double hysteresis_closed_loop_fraction = 0;
  double hysteresis_open_loop_fraction = 0;
  double drift_m_per_s = 0;         // open loop
  double creep_per_decade = 0;      // open loop: creep per decade of time after a move
};

struct ParticleParams {
  double radius_m = 0;                // R_a
  double youngs_modulus_Pa = 0;       // E_a
  double poisson_ratio = 0;           // nu_a
  double density_kg_per_m3 = 0;
  double substrate_contact_potential_V = 0;  // U particle-substrate (Sec. 6.3.3)
  double out_of_roundness = 0;        // epsilon: radius R_a (1 + epsilon cos 2 phi) in the body frame
};

struct PushingParams {
  double friction_static_particle_substrate = 0;   // mu_as^s
  double friction_static_tip_particle = 0;         // mu_ta^s
  double friction_kinetic_particle_substrate = 0;  // mu_as^k
  double friction_kinetic_tip_particle = 0;        // mu_ta^k
  double speed_m_per_s = 0;                        // V = dy_s/dt
  double contact_angle_deg = 0;                    // beta
  DerjaguinGammaRule derjaguin_gamma = DerjaguinGammaRule::keep;
  double shear_strength_Pa = 0;                    // kappa: f* = kappa pi a*^2 (Eq. 7.20)
  double slip_weakening_distance_m = 0;            // d_c: static -> kinetic over this slip (0: the contact radius)
  double rolling_resistance_fraction = 0;          // lambda_r: M_r = lambda_r a (P + A)
  double direction_deg = 0;                        // phi: push direction from the cantilever axis
};

// Approach-retract force curves (Sec. 6.4.5; physics/probe/force_curve.hpp).
struct ForceCurveParams {
  double speed_m_per_s = 0;   // base speed toward and away from the sample
  double start_gap_m = 0;     // base gap at the start and the end of the cycle
  double max_load_N = 0;      // turn-around load
  double step_m = 0;          // base step between curve points
};

// One complete, validated parameter set (all SI).
struct Params {
  std::string preset;               // "thesis-6.3.4", or "" for a file without name
  std::string source;               // where the values come from (thesis section)
  std::vector<std::string> errata;  // ERRATA choices this set makes
  std::vector<std::string> notes;   // assumptions for values the thesis does not give
  std::string origin;               // file path (for messages)

  TipParams tip;
  SampleParams sample;
  InteractionParams interaction;
  EnvironmentParams environment;
  ElectrostaticParams electrostatic;
  CantileverParams cantilever;
  ElectronicsParams electronics;
  StageParams stage;
  ParticleParams particle;
  PushingParams pushing;
  ForceCurveParams force_curve;
};

// ---------------------------------------------------------------- schema
enum class ParamNeed { required, defaulted, derived };

struct ParamSpec {
  const char* key;
  const char* group;
  const char* unit;          // "m", "Pa", "1" for dimensionless, "" for choices
  const char* doc;
  double min, max;           // inclusive bounds (numeric keys)
  ParamNeed need;
  double default_value;      // ParamNeed::defaulted
  const char* derived_doc;   // ParamNeed::derived: how the default is computed
  double (*derive)(const Params&);          // ParamNeed::derived
  std::vector<const char*> choices;         // non-empty: a choice key (value = index)
  void (*set)(Params&, double);
  double (*get)(const Params&);
};

// All keys, in resolution order (a derived default only uses keys above it).
const std::vector<ParamSpec>& param_schema();
const ParamSpec* find_param(std::string_view key);

// A raw value before validation: the text or number given, and where.
struct RawParam {
  std::string key;
  json::Value value;    // number, or string for choice keys
  std::string origin;   // "assets/params/x.json" or "command line"
};

// A raw value from text: a number for numeric keys when the text is one,
// the text itself otherwise (then validation names it).
RawParam raw_param_from_text(const std::string& key, const std::string& text, const std::string& origin);

// Overrides from the command line, applied after the file ("key=value").
using ParamOverrides = std::vector<RawParam>;
// Parse "k1=v1,k2=v2" (the --set option) into overrides; InputError naming
// the item when malformed. Values are numbers, or strings for choice keys.
ParamOverrides parse_overrides(const std::string& text, const std::string& origin = "command line --set");

// Validate one raw value against its key's schema row (unknown key, type,
// range); returns the stored number (a choice's index). For commands that
// take values outside a parameter set (e.g. `contact --radius-m`).
double validate_param(const RawParam& raw);

// Load and validate a parameter file plus overrides (later entries win).
Params load_params(const std::string& path, const ParamOverrides& overrides = {});
// The same from an already parsed document; `origin` names it in messages.
Params params_from_json(const json::Value& doc, const std::string& origin, const ParamOverrides& overrides = {});
// Only the overrides (and defaults): for commands that take every required
// value on the command line.
Params params_from_overrides(const ParamOverrides& overrides);

// The resolved set as a document of the file format (all keys written).
json::Value params_to_json(const Params& params);
// Read one value by key (choices as their index): for generic tools.
double param_value(const Params& params, std::string_view key);
// The schema as a Markdown table (docs/physics.md embeds it).
std::string param_schema_markdown();

}  // namespace telenano::physics

// Parameter sets: every preset loads; the loader's rejections are one line
// naming the file, the key, the value and the allowed range; overrides are
// validated like the file; derived defaults follow their inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "physics/core/error.hpp"
#include "physics/params/params.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

std::string preset(const std::string& name) { return std::string(TELENANO_SOURCE_DIR) + "/assets/params/" + name + ".json"; }

// A file in a per-test temporary folder.
std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("telenano_test_params_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

const char* kMinimal = R"({"source": "test", "values": {
  "tip_radius_m": 30e-9, "tip_youngs_modulus_Pa": 110e9, "tip_poisson_ratio": 0.27,
  "sample_youngs_modulus_Pa": 110e9, "sample_poisson_ratio": 0.27, "hamaker_J": 1.33e-19 %EXTRA%}})";

std::string minimal(const std::string& extra = "") {
  std::string s = kMinimal;
  s.replace(s.find("%EXTRA%"), 7, extra);
  return s;
}

// The message of the InputError thrown by f.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_contains(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' missing in: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line: " << msg;
}

}  // namespace

TEST(Params, AllPresetsLoadWithTheirSource) {
  for (const char* name : {"thesis-6.3.4", "thesis-si-si", "thesis-table-6.2", "thesis-6.7.1", "thesis-7.5.4"}) {
    const Params p = load_params(preset(name));
    EXPECT_EQ(p.preset, name);
    EXPECT_NE(p.source.find("thesis"), std::string::npos) << name;
    EXPECT_FALSE(p.errata.empty()) << name;
    EXPECT_GT(p.tip.radius_m, 0) << name;
  }
}

TEST(Params, PresetValuesAreTheThesisValues) {
  const Params a = load_params(preset("thesis-6.3.4"));
  EXPECT_DOUBLE_EQ(a.tip.radius_m, 30e-9);
  EXPECT_DOUBLE_EQ(a.interaction.hamaker_J, 2.03e-19);
  EXPECT_DOUBLE_EQ(a.environment.kelvin_radius_m, 1.06e-9);
  EXPECT_DOUBLE_EQ(a.environment.meniscus_formation_distance_m, 10e-9);
  EXPECT_DOUBLE_EQ(a.electrostatic.contact_potential_V, 0.25);
  EXPECT_DOUBLE_EQ(a.electrostatic.threshold_m, a.interaction.interatomic_distance_m);  // h* = a0

  const Params t = load_params(preset("thesis-table-6.2"));
  EXPECT_DOUBLE_EQ(t.cantilever.stiffness_N_per_m, 40);
  EXPECT_DOUBLE_EQ(t.sample.youngs_modulus_Pa, 4e9);
  EXPECT_DOUBLE_EQ(t.environment.meniscus_break_distance_m, 4e-9);
  // sigma = 3.49 A is 30^(1/6) a0 with a0 = 1.98 A (within the 3 printed digits).
  EXPECT_NEAR(std::pow(30.0, 1.0 / 6.0) * t.interaction.interatomic_distance_m, 3.49e-10, 0.005e-10);

  const Params k = load_params(preset("thesis-7.5.4"));
  EXPECT_DOUBLE_EQ(k.particle.radius_m, 1e-6);
  EXPECT_DOUBLE_EQ(k.cantilever.length_z_m, 6.7e-6);
  EXPECT_DOUBLE_EQ(k.pushing.friction_static_particle_substrate, 0.3);
  EXPECT_DOUBLE_EQ(k.pushing.friction_kinetic_tip_particle, 0.2);
  EXPECT_DOUBLE_EQ(k.pushing.contact_angle_deg, 30);
  EXPECT_DOUBLE_EQ(k.cantilever.tilt_deg, 15);
}

TEST(Params, DerivedDefaultsFollowTheirInputs) {
  const Params p = params_from_json(json::parse(minimal(R"(, "humidity_percent": 40)")), "mem");
  EXPECT_NEAR(p.environment.kelvin_radius_m, -0.54e-9 / std::log(0.40), 1e-15);  // 0.589 nm, natural log
  EXPECT_DOUBLE_EQ(p.environment.liquid_film_thickness_m, 0.5 * p.environment.meniscus_formation_distance_m);
  EXPECT_DOUBLE_EQ(p.interaction.work_of_adhesion_J_per_m2, 2 * p.environment.liquid_surface_tension_J_per_m2);
  EXPECT_DOUBLE_EQ(p.interaction.md_z0_m, p.interaction.interatomic_distance_m);
  // An override of an input moves the derived value with it.
  const Params q = params_from_json(json::parse(minimal()), "mem", parse_overrides("humidity_percent=20"));
  EXPECT_NEAR(q.environment.kelvin_radius_m, -0.54e-9 / std::log(0.20), 1e-15);
}

TEST(Params, OverridesWinAndAreValidated) {
  const Params p = load_params(preset("thesis-si-si"), parse_overrides("tip_radius_m=20e-9,contact_model=jkr"));
  EXPECT_DOUBLE_EQ(p.tip.radius_m, 20e-9);
  EXPECT_EQ(p.interaction.contact_model, ContactModelKind::jkr);
  const std::string msg =
      error_of([] { load_params(preset("thesis-si-si"), parse_overrides("tip_radius_m=-1")); });
  expect_contains(msg, {"command line", "tip_radius_m", "-1", "[1e-10, 1e-04] m"});
  expect_contains(error_of([] { parse_overrides("tip_radius_m"); }), {"tip_radius_m", "key=value"});
  expect_contains(error_of([] { load_params(preset("thesis-si-si"), parse_overrides("tip_radius_m=abc")); }),
                  {"tip_radius_m", "'abc'", "not a number", "[1e-10, 1e-04] m"});
}

TEST(Params, UnknownKeyNamesFileKeyValueAndSuggestion) {
  const std::string path = write_temp("unknown.json", minimal(R"(, "tip_radus_m": 3e-8)"));
  const std::string msg = error_of([&] { load_params(path); });
  expect_contains(msg, {path.c_str(), "unknown key 'tip_radus_m'", "3e-08", "did you mean 'tip_radius_m'"});
}

TEST(Params, MissingRequiredKeyNamesFileKeyAndRange) {
  const std::string path = write_temp("missing.json", R"({"source": "t", "values": {"tip_radius_m": 3e-8}})");
  const std::string msg = error_of([&] { load_params(path); });
  expect_contains(msg, {path.c_str(), "missing required key 'tip_youngs_modulus_Pa'", "value: none",
                        "[1000000, 2000000000000] Pa"});
}

TEST(Params, OutOfRangeNamesFileKeyValueAndRange) {
  const std::string path = write_temp("range.json", minimal(R"(, "humidity_percent": 120)"));
  const std::string msg = error_of([&] { load_params(path); });
  expect_contains(msg, {path.c_str(), "key 'humidity_percent'", "= 120", "out of range", "[0, 99] %"});
  // A choice key names its choices.
  const std::string path2 = write_temp("choice.json", minimal(R"(, "tip_shape": "pyramid")"));
  expect_contains(error_of([&] { load_params(path2); }),
                  {path2.c_str(), "tip_shape", "'pyramid'", "sphere|cone|flat-punch"});
  // A cross-key bound: the meniscus cannot break before it forms.
  const std::string path3 = write_temp(
      "break.json", minimal(R"(, "meniscus_formation_distance_m": 5e-9, "meniscus_break_distance_m": 1e-9)"));
  expect_contains(error_of([&] { load_params(path3); }), {path3.c_str(), "meniscus_break_distance_m", "1e-09", "5e-09"});
}

TEST(Params, MalformedJsonNamesFileAndPosition) {
  const std::string path = write_temp("bad.json", "{\"source\": \"t\",\n \"values\": {\"tip_radius_m\": 3e-8,}}");
  const std::string msg = error_of([&] { load_params(path); });
  expect_contains(msg, {(path + ":2:").c_str()});
  EXPECT_THROW(load_params(path + ".absent"), FileError);
}

TEST(Params, FileStructureIsChecked) {
  expect_contains(error_of([] { params_from_json(json::parse(R"({"values": {}})"), "f.json"); }),
                  {"f.json", "'source'"});
  expect_contains(error_of([] { params_from_json(json::parse(R"({"source": "s", "valeus": {}})"), "f.json"); }),
                  {"f.json", "unknown top-level key 'valeus'"});
}

TEST(Params, RoundTripThroughJsonKeepsEveryValue) {
  const Params p = load_params(preset("thesis-7.5.4"));
  const Params q = params_from_json(params_to_json(p), "round-trip");
  for (const auto& s : param_schema()) EXPECT_EQ(param_value(p, s.key), param_value(q, s.key)) << s.key;
}

TEST(Params, SchemaKeysCarryUnitsAndSaneBounds) {
  for (const auto& s : param_schema()) {
    if (s.choices.empty()) {
      EXPECT_LT(s.min, s.max) << s.key;
      EXPECT_STRNE(s.unit, "") << s.key;
      if (s.need == ParamNeed::defaulted) {
        EXPECT_GE(s.default_value, s.min) << s.key;
        EXPECT_LE(s.default_value, s.max) << s.key;
      }
    } else {
      EXPECT_LT(s.default_value, double(s.choices.size())) << s.key;
    }
    EXPECT_EQ(find_param(s.key), &s) << "duplicate key " << s.key;
  }
}

TEST(ParamsDoc, EveryKeyIsDocumented) {
  // docs/physics.md carries the schema table; a key added to the schema
  // must get its row there (the failure prints it, ready to paste).
  std::ifstream in(std::string(TELENANO_SOURCE_DIR) + "/docs/physics.md");
  ASSERT_TRUE(in.good()) << "docs/physics.md missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string table = param_schema_markdown();
  for (const auto& s : param_schema()) {
    const std::string cell = std::string("`") + s.key + "`";
    if (doc.find("| " + cell + " |") != std::string::npos) continue;
    const auto at = table.find("| " + cell + " |");
    ADD_FAILURE() << "docs/physics.md lacks the row of " << s.key << ":\n"
                  << table.substr(at, table.find('\n', at) - at + 1);
  }
}

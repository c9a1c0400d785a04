// Rig files (haptics/slaves/rig_file.hpp): validated like the parameter sets
// (key, value, range, "did you mean"), kinds kept apart, calibrations applied.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "haptics/slaves/rig_file.hpp"
#include "physics/core/error.hpp"

namespace telenano::haptics {
namespace {

const std::string kSimRig = std::string(TELENANO_SOURCE_DIR) + "/assets/rigs/thesis-daq-sim.json";

json::Value sim_rig() { return json::parse_file(kSimRig); }

std::string refusal(const json::Value& doc) {
  try {
    rig_from_json(doc, "my.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RigFile, TheShippedSimulatedRigIsTheThesisRig) {
  const RigConfig r = rig_from_json(sim_rig(), kSimRig);
  EXPECT_EQ(r.kind, RigKind::comedi);
  EXPECT_EQ(r.device, "sim");
  EXPECT_EQ(r.axes[2].reference.subdevice, 1);
  EXPECT_EQ(r.axes[2].reference.channel, 2);
  EXPECT_EQ(r.axes[2].sensor.subdevice, 0);  // shared by every A/D channel
  EXPECT_EQ(r.deflection.channel, 3);
  EXPECT_TRUE(r.has_offset_channel);
  EXPECT_DOUBLE_EQ(r.axes[0].reference_m_per_V, 10e-6);  // 100 um over 0-10 V
  EXPECT_DOUBLE_EQ(r.bridge.gain_1, 100);                 // G1 = G2 = 100 (Sec. 3.1)
  EXPECT_DOUBLE_EQ(r.bridge.sensitivity_m_per_V, 0.033e-6);
  EXPECT_DOUBLE_EQ(r.k_c_N_per_m, 8);
  // Defaults from the schema.
  EXPECT_DOUBLE_EQ(r.limits.beyond_contact_m, 0.4e-6);
  EXPECT_DOUBLE_EQ(r.approach.contact_threshold_V, 0.25);
}

TEST(RigFile, AnUnknownKeyIsRefusedWithDidYouMean) {
  json::Value doc = sim_rig();
  doc["values"]["z_refrence_channel"] = 2;
  const std::string e = refusal(doc);
  EXPECT_NE(e.find("my.json: unknown key 'z_refrence_channel' = 2"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'z_reference_channel'?"), std::string::npos) << e;
}

TEST(RigFile, OutOfRangeAndWrongTypeNameTheKeyValueAndRange) {
  json::Value doc = sim_rig();
  doc["values"]["z_slew_limit_m_per_s"] = 5.0;
  EXPECT_NE(refusal(doc).find("key 'z_slew_limit_m_per_s' = 5 is out of range (allowed range [1e-09, 1] m/s)"),
            std::string::npos);
  doc = sim_rig();
  doc["values"]["z_reference_channel"] = 2.5;
  EXPECT_NE(refusal(doc).find("key 'z_reference_channel' = 2.5 is out of range (allowed range [0, 4095] (a whole number))"),
            std::string::npos)
      << refusal(doc);
  doc = sim_rig();
  doc["values"]["ai_aref"] = "floating";
  EXPECT_NE(refusal(doc).find("key 'ai_aref' = 'floating' is not allowed (allowed: one of ground|common|diff|other)"),
            std::string::npos);
  doc = sim_rig();
  doc["values"]["device"] = 3;
  EXPECT_NE(refusal(doc).find("key 'device' = 3 is not a string"), std::string::npos);
}

TEST(RigFile, RequiredKeysAndKindsAreEnforced) {
  json::Value doc = sim_rig();
  auto& values = doc["values"].as_object();
  values.erase(std::find_if(values.begin(), values.end(), [](const json::Member& m) { return m.first == "deflection_channel"; }));
  EXPECT_NE(refusal(doc).find("missing required key 'deflection_channel'"), std::string::npos);
  // A nanonis key in a comedi file.
  doc = sim_rig();
  doc["values"]["z_signal"] = "Z (m)";
  EXPECT_NE(refusal(doc).find("key 'z_signal' = 'Z (m)' applies to nanonis rigs only (this rig's kind is comedi)"),
            std::string::npos);
}

TEST(RigFile, TwoAxesOnOneChannelAreRefused) {
  json::Value doc = sim_rig();
  doc["values"]["y_sensor_channel"] = 0;
  EXPECT_NE(refusal(doc).find("key 'y_sensor_channel' = 0 is the A/D channel of 'x_sensor_channel' already"),
            std::string::npos)
      << refusal(doc);
  doc = sim_rig();
  doc["values"]["z_reference_m_per_V"] = 0;
  EXPECT_NE(refusal(doc).find("key 'z_reference_m_per_V' = 0"), std::string::npos);
}

TEST(RigFile, ACalibrationIsAppliedWithItsDateAndOnlyCalibratedKeys) {
  RigConfig r = rig_from_json(sim_rig(), kSimRig);
  r.k_c_N_per_m = 2.5;
  r.bridge.sensitivity_m_per_V = 41e-9;
  r.cantilever_name = "lever 7";
  const json::Value cal =
      calibration_document(r, {"cantilever_name", "cantilever_stiffness_N_per_m", "deflection_sensitivity_m_per_V"},
                           "2024-06-01T10:00:00Z");
  RigConfig fresh = rig_from_json(sim_rig(), kSimRig);
  apply_calibration(fresh, cal, "lever7.cal.json");
  EXPECT_DOUBLE_EQ(fresh.k_c_N_per_m, 2.5);
  EXPECT_DOUBLE_EQ(fresh.bridge.sensitivity_m_per_V, 41e-9);
  EXPECT_EQ(fresh.cantilever_name, "lever 7");
  EXPECT_EQ(fresh.calibration_date, "2024-06-01T10:00:00Z");
  EXPECT_EQ(fresh.calibration_file, "lever7.cal.json");
  // A channel is not a calibrated value.
  json::Value bad = cal;
  bad["values"]["z_reference_channel"] = 1;
  EXPECT_THROW(apply_calibration(fresh, bad, "bad.cal.json"), InputError);
}

TEST(RigFile, TheCalibrationBesideTheRigFileIsFoundByItself) {
  const auto dir = std::filesystem::temp_directory_path() / ("telenano-rigfile-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string rig = (dir / "myrig.json").string();
  std::filesystem::copy_file(kSimRig, rig, std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(calibration_path_for(rig), (dir / "myrig.cal.json").string());
  EXPECT_TRUE(load_rig(rig).calibration_file.empty());
  RigConfig r = rig_from_json(sim_rig(), rig);
  r.k_c_N_per_m = 3;
  std::ofstream(calibration_path_for(rig)) << calibration_document(r, {"cantilever_stiffness_N_per_m"}, "today").dump();
  const RigConfig loaded = load_rig(rig);
  EXPECT_DOUBLE_EQ(loaded.k_c_N_per_m, 3);
  EXPECT_EQ(loaded.calibration_file, calibration_path_for(rig));
  std::filesystem::remove_all(dir);
}

TEST(RigFile, EveryKeyIsDocumentedInDocsRig) {
  std::ifstream in(std::string(TELENANO_SOURCE_DIR) + "/docs/rig.md");
  ASSERT_TRUE(in.good()) << "docs/rig.md missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string table = rig_schema_markdown();
  for (const auto& key : rig_keys()) {
    const std::string cell = "| `" + key + "` |";
    if (doc.find(cell) != std::string::npos) continue;
    const auto at = table.find(cell);
    ADD_FAILURE() << "docs/rig.md lacks the row of " << key << ":\n" << table.substr(at, table.find('\n', at) - at + 1);
  }
}

}  // namespace
}  // namespace telenano::haptics

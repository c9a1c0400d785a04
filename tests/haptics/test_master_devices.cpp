// Device selection: null, virtual, and the Comedi backend with its fallback.
#include <gtest/gtest.h>

#include "haptics/devices/comedi_device.hpp"
#include "haptics/devices/master_factory.hpp"
#include "haptics/devices/null_device.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::haptics;

TEST(MasterDevices, NullDeviceReadsZerosAndIgnoresCommands) {
  NullMasterDevice dev;
  dev.command_force(5);
  dev.advance(0, 1e-3);
  EXPECT_EQ(dev.read().position_m, 0.0);
  EXPECT_EQ(dev.read().operator_force_N, 0.0);
  EXPECT_EQ(dev.motor_force_N(), 0.0);
  EXPECT_EQ(dev.specs().name, "null");
}

TEST(MasterDevices, VirtualSpecsInSI) {
  const MasterChoice c = open_master(MasterKind::virtual_motor, LinearMotorParams{}, nullptr);
  const MasterSpecs& s = c.device->specs();
  EXPECT_EQ(c.kind, MasterKind::virtual_motor);
  EXPECT_DOUBLE_EQ(s.range_m(), 0.02);
  EXPECT_DOUBLE_EQ(s.max_force_N, 18.0);
  EXPECT_NEAR(s.bandwidth_Hz, 1.3178, 1e-4);
  EXPECT_DOUBLE_EQ(s.position_resolution_m, 40e-6);
  EXPECT_DOUBLE_EQ(s.force_resolution_N, 0.1);
  EXPECT_TRUE(s.simulated);
  EXPECT_THROW(parse_master_kind("phantom"), InputError);
  for (MasterKind k : {MasterKind::virtual_motor, MasterKind::comedi, MasterKind::null})
    EXPECT_EQ(parse_master_kind(master_kind_name(k)), k);
}

TEST(MasterDevices, BackendCompiledWhenComediIsInstalled) {
#ifdef TELENANO_HAVE_COMEDI
  EXPECT_TRUE(comedi_backend_compiled());
#else
  EXPECT_FALSE(comedi_backend_compiled());
#endif
}

// Without a /dev/comedi* node the factory says why and falls back.
TEST(MasterDevices, ComediFallsBackToVirtualWithAReason) {
  if (!comedi_device_nodes().empty()) GTEST_SKIP() << "a Comedi board is attached here";
  const MasterChoice c = open_master(MasterKind::comedi, LinearMotorParams{}, nullptr);
  ASSERT_TRUE(c.device);
  EXPECT_EQ(c.kind, MasterKind::virtual_motor);
  EXPECT_TRUE(c.fell_back);
  if (comedi_backend_compiled())
    EXPECT_NE(c.message.find("no /dev/comedi"), std::string::npos) << c.message;
  else
    EXPECT_NE(c.message.find("without the Comedi backend"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("virtual"), std::string::npos);
}

TEST(MasterDevices, ComediParameterFile) {
  const ComediMasterConfig c = read_comedi_config(TELENANO_SOURCE_DIR "/assets/params/haptics/master-comedi.json");
  EXPECT_EQ(c.device, "/dev/comedi0");
  EXPECT_EQ(c.force.channel, 1);
  EXPECT_EQ(c.motor.subdevice, 1);
  EXPECT_DOUBLE_EQ(c.force.si_per_V, 1.8);
  EXPECT_DOUBLE_EQ(c.arm.T_m_s, 0.0011);
  EXPECT_THROW(comedi_config_from_json(json::parse(R"({"position": {"chanel": 1}})"), "x"), InputError);
  EXPECT_THROW(comedi_config_from_json(json::parse(R"({"force": {"aref": "floating"}})"), "x"), InputError);
  EXPECT_THROW(comedi_config_from_json(json::parse(R"({"motor": {"V_per_N": 0}})"), "x"), InputError);
  EXPECT_THROW(comedi_config_from_json(json::parse(R"({"position": {"channel": -1}})"), "x"), InputError);
}

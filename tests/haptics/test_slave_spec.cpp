// The one --slave parser (haptics/slaves/slave_factory.hpp): every kind,
// net:// (the link's slave kind) included, and one clear line for each
// malformed text.
#include <gtest/gtest.h>

#include "haptics/slaves/slave_factory.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using haptics::SlaveKind;

TEST(SlaveSpec, EachKindParsesWithItsAddressOrRig) {
  EXPECT_EQ(haptics::parse_slave_spec("sim").kind, SlaveKind::sim);
  const haptics::SlaveSpec comedi = haptics::parse_slave_spec("comedi:rig.json");
  EXPECT_EQ(comedi.kind, SlaveKind::comedi);
  EXPECT_EQ(comedi.rig_path, "rig.json");
  const haptics::SlaveSpec nanonis = haptics::parse_slave_spec("nanonis://127.0.0.1:6501?cal=c.json");
  EXPECT_EQ(nanonis.kind, SlaveKind::nanonis);
  EXPECT_EQ(nanonis.host, "127.0.0.1");
  EXPECT_EQ(nanonis.port, 6501);
  EXPECT_EQ(nanonis.calibration, "c.json");
  EXPECT_TRUE(nanonis.shipped_rig);
  const haptics::SlaveSpec net = haptics::parse_slave_spec("net://[::1]:40123");
  EXPECT_EQ(net.kind, SlaveKind::net);
  EXPECT_EQ(net.host, "::1") << "the brackets of an IPv6 host are not part of it";
  EXPECT_EQ(net.port, 40123);
  EXPECT_FALSE(net.shipped_rig) << "a net:// slave has no rig file here";
  EXPECT_STREQ(haptics::slave_kind_name(SlaveKind::net), "net");
}

TEST(SlaveSpec, MalformedTextsAreRefusedSayingWhy) {
  const auto why = [](const std::string& text) {
    try {
      haptics::parse_slave_spec(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(why("net://127.0.0.1").find("needs HOST:PORT"), std::string::npos);
  EXPECT_NE(why("net://127.0.0.1:0").find("not 1..65535"), std::string::npos);
  EXPECT_NE(why("net://127.0.0.1:70000").find("not 1..65535"), std::string::npos);
  EXPECT_NE(why("net://127.0.0.1:5?rig=r.json").find("takes no options"), std::string::npos);
  EXPECT_NE(why("tcp://127.0.0.1:5").find("unknown slave kind"), std::string::npos);
  // Every refusal names what was given and what is expected, net:// included.
  EXPECT_NE(why("tcp://x:5").find("'tcp://x:5'"), std::string::npos);
  EXPECT_NE(why("tcp://x:5").find("net://HOST:PORT"), std::string::npos);
}

TEST(SlaveSpec, OpeningANetSlaveOutsideTheLinkIsRefused) {
  // Commands that do not drive a slave across the link (calibrate, rig
  // check) get one line instead of a half-opened rig.
  haptics::SlaveSetup setup;
  try {
    haptics::open_slave(haptics::parse_slave_spec("net://127.0.0.1:5"), "", setup);
    FAIL() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("teleop and push do"), std::string::npos) << e.what();
  }
}

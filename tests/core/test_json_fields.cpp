// The table-driven JSON writer: a field list writes an object in the list's
// order with each member's own value, computed and renamed fields beside
// members, containers as arrays, and lists its keys.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "physics/core/json_fields.hpp"

using namespace telenano;

namespace {

struct Probe {
  double radius_m = 2e-8;
  int points = 3;
  bool contact = true;
  std::string name = "tip";
  std::vector<double> z_m = {1e-9, -0.5};
  std::size_t count = 7;
};

const json::Fields<Probe> kProbe = {
    TELENANO_JSON_MEMBERS(Probe, name, radius_m),
    json::field("n_points", &Probe::points),
    json::field<Probe>("diameter_m", [](const Probe& p) { return 2 * p.radius_m; }),
    TELENANO_JSON_MEMBERS(Probe, contact, z_m, count),
};

}  // namespace

TEST(JsonFields, WritesTheListsOrderWithEachMembersValue) {
  Probe p;
  p.radius_m = 0.1;  // 0.1 and 0.2 are not exact doubles: written as format_number writes them
  EXPECT_EQ(json::object(p, kProbe).dump(),
            R"({"name": "tip", "radius_m": 0.1, "n_points": 3, "diameter_m": 0.2, "contact": true, "z_m": [1e-09, -0.5], "count": 7})");
}

TEST(JsonFields, PutAppendsAfterWhatTheObjectHolds) {
  json::Value out;
  out["first"] = 1;
  json::put(out, Probe{}, {TELENANO_JSON_MEMBERS(Probe, points)});
  out["last"] = "x";
  EXPECT_EQ(out.dump(), R"({"first": 1, "points": 3, "last": "x"})");
}

TEST(JsonFields, ArraysHoldOneObjectPerItemAndStayArraysWhenEmpty) {
  std::vector<Probe> probes(2);
  probes[1].points = 9;
  const json::Fields<Probe> points = {TELENANO_JSON_MEMBERS(Probe, points)};
  EXPECT_EQ(json::array(probes, points).dump(), R"([{"points": 3}, {"points": 9}])");
  EXPECT_EQ(json::array(std::vector<Probe>{}, points).dump(), "[]");
}

TEST(JsonFields, KeysAreListedInWritingOrder) {
  EXPECT_EQ(json::keys(kProbe),
            (std::vector<std::string>{"name", "radius_m", "n_points", "diameter_m", "contact", "z_m", "count"}));
}

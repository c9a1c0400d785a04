// The rig-file schema: one row per key with its group, unit, bounds,
// default (or "required"), the rig kinds it applies to and a sentence; the
// loader checks every value through physics/params/key_rules.hpp.
#include "haptics/slaves/rig_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "physics/core/error.hpp"
#include "physics/params/key_rules.hpp"

namespace telenano::haptics {

namespace {

using physics::KeyType;
constexpr unsigned kComedi = 1, kNanonis = 2, kBoth = 3;

struct RigKey {
  const char* key;
  const char* group;
  KeyType type;
  const char* unit;
  double min, max;
  std::vector<const char*> choices;
  unsigned kinds;
  bool required;
  double default_number;
  const char* default_text;
  bool calibrated;  // written by calibrate --save
  const char* doc;
  void (*set)(RigConfig&, double);
  void (*set_text)(RigConfig&, const std::string&);
  double (*get)(const RigConfig&);
  std::string (*get_text)(const RigConfig&);
};

#define RIG_GETSET(FIELD, T)                                                                         \
  [](RigConfig& r, double v) { r.FIELD = static_cast<T>(v); }, nullptr,                                \
      [](const RigConfig& r) -> double { return static_cast<double>(r.FIELD); }, nullptr
#define RIG_NUM(FIELD, KEY, GROUP, UNIT, MIN, MAX, DEFAULT, KINDS, DOC) \
  RigKey{KEY, GROUP, KeyType::number, UNIT, MIN, MAX, {}, KINDS, false, DEFAULT, "", false, DOC, RIG_GETSET(FIELD, double)}
#define RIG_CAL(FIELD, KEY, GROUP, UNIT, MIN, MAX, DEFAULT, KINDS, DOC) \
  RigKey{KEY, GROUP, KeyType::number, UNIT, MIN, MAX, {}, KINDS, false, DEFAULT, "", true, DOC, RIG_GETSET(FIELD, double)}
#define RIG_INT(FIELD, KEY, GROUP, MIN, MAX, DEFAULT, KINDS, DOC) \
  RigKey{KEY, GROUP, KeyType::integer, "1", MIN, MAX, {}, KINDS, false, DEFAULT, "", false, DOC, RIG_GETSET(FIELD, int)}
#define RIG_REQ_INT(FIELD, KEY, GROUP, MIN, MAX, KINDS, DOC) \
  RigKey{KEY, GROUP, KeyType::integer, "1", MIN, MAX, {}, KINDS, true, 0, "", false, DOC, RIG_GETSET(FIELD, int)}
#define RIG_REQ_NUM(FIELD, KEY, GROUP, UNIT, MIN, MAX, KINDS, DOC) \
  RigKey{KEY, GROUP, KeyType::number, UNIT, MIN, MAX, {}, KINDS, true, 0, "", false, DOC, RIG_GETSET(FIELD, double)}
#define RIG_TEXT_ROW(FIELD, KEY, GROUP, REQUIRED, DEFAULT, KINDS, CAL, DOC)                                         \
  RigKey{KEY, GROUP, KeyType::text, "", 0, 0, {}, KINDS, REQUIRED, 0, DEFAULT, CAL, DOC, nullptr,                   \
         [](RigConfig& r, const std::string& v) { r.FIELD = v; }, nullptr, [](const RigConfig& r) { return r.FIELD; }}
#define RIG_TEXT(FIELD, KEY, GROUP, DEFAULT, KINDS, DOC) RIG_TEXT_ROW(FIELD, KEY, GROUP, false, DEFAULT, KINDS, false, DOC)
#define RIG_CHOICE(FIELD, ENUM, KEY, GROUP, DEFAULT_INDEX, KINDS, DOC, ...)                                      \
  RigKey{KEY, GROUP, KeyType::choice, "", 0, 0, {__VA_ARGS__}, KINDS, false, DEFAULT_INDEX, "", false, DOC,      \
         [](RigConfig& r, double v) { r.FIELD = static_cast<ENUM>(static_cast<int>(v)); }, nullptr,              \
         [](const RigConfig& r) -> double { return static_cast<double>(static_cast<int>(r.FIELD)); }, nullptr}

// The per-axis rows of the comedi kind.
#define RIG_AXIS(I, AXIS)                                                                                               \
  RIG_REQ_INT(axes[I].reference.channel, AXIS "_reference_channel", "channels", 0, 4095, kComedi,                     \
              "D/A channel of the " AXIS " stage controller's position input (on ao_subdevice)"),                     \
      RIG_REQ_INT(axes[I].sensor.channel, AXIS "_sensor_channel", "channels", 0, 4095, kComedi,                       \
                  "A/D channel of the " AXIS " LVDT monitor output (on ai_subdevice)"),                               \
      RIG_REQ_NUM(axes[I].reference_m_per_V, AXIS "_reference_m_per_V", "conversion", "m/V", -1e-3, 1e-3, kComedi,    \
                  "stage position per volt of the " AXIS " reference (P-762.3L: 100 um over 0-10 V, 10e-6; the "      \
                  "sign says which way is +" AXIS ")"),                                                                 \
      RIG_REQ_NUM(axes[I].sensor_m_per_V, AXIS "_sensor_m_per_V", "conversion", "m/V", -1e-3, 1e-3, kComedi,          \
                  "stage position per volt of the " AXIS " LVDT monitor"),                                              \
      RIG_CAL(axes[I].settling_time_s, AXIS "_settling_time_s", "calibration", "s", 0, 10, 0, kBoth,                  \
              "calibrated 2 % settling time of a step on " AXIS " (calibrate stage; 0: not calibrated)"),             \
      RIG_CAL(axes[I].overshoot, AXIS "_overshoot", "calibration", "1", 0, 10, 0, kBoth,                              \
              "calibrated overshoot of a step on " AXIS ", a fraction of the step (calibrate stage)")

const std::vector<RigKey>& rig_schema() {
  static const std::vector<RigKey> schema = {
      // ------------------------------------------------------------ what
      RIG_CHOICE(kind, RigKind, "kind", "rig", 0, kBoth,
                 "comedi: the thesis' DAQ rig (Ch. 3); nanonis: a SPECS Nanonis controller over TCP", "comedi",
                 "nanonis"),
      RIG_TEXT_ROW(device, "device", "board", true, "", kComedi, false,
                   "Comedi device node (/dev/comedi0), or sim for the simulated board wired as the thesis rig"),
      RIG_TEXT(daq_calibration, "daq_calibration", "board", "hardware", kComedi,
               "the board's own conversion: hardware (its calibration), none (the range table) or the path of a "
               "comedi_soft_calibrate file"),
      RIG_REQ_INT(axes[0].reference.subdevice, "ao_subdevice", "board", 0, 255, kComedi,
                  "the analog-output (D/A) subdevice of the stage references"),
      RIG_INT(axes[0].reference.range, "ao_range", "board", 0, 255, 0, kComedi, "range index of every D/A channel"),
      RIG_REQ_INT(axes[0].sensor.subdevice, "ai_subdevice", "board", 0, 255, kComedi,
                  "the analog-input (A/D) subdevice of the LVDTs and the bridge amplifier"),
      RIG_INT(axes[0].sensor.range, "sensor_range", "board", 0, 255, 0, kComedi, "range index of the LVDT channels"),
      RIG_INT(deflection.range, "deflection_range", "board", 0, 255, 0, kComedi, "range index of the deflection channel"),
      RIG_CHOICE(deflection.aref, DaqAref, "ai_aref", "board", 0, kComedi, "analog reference of every A/D channel",
                 "ground", "common", "diff", "other"),
      // ------------------------------------------------------------ channels
      RIG_AXIS(0, "x"), RIG_AXIS(1, "y"), RIG_AXIS(2, "z"),
      RIG_REQ_INT(deflection.channel, "deflection_channel", "channels", 0, 4095, kComedi,
                  "A/D channel of the bridge amplifier's output V = G2 (G1 V_out + V_off) (Fig. 3.3)"),
      RIG_INT(offset.channel, "offset_channel", "channels", -1, 4095, -1, kComedi,
              "D/A channel of the amplifier's offset input V_off (-1: none; V_off is then applied in software)"),
      RIG_NUM(stage_travel_m, "stage_travel_m", "conversion", "m", 1e-7, 1, 100e-6, kComedi,
              "each stage axis moves over [0, travel] (P-762.3L: 100 um, Sec. 3.5)"),
      // ------------------------------------------------------------ nanonis
      RIG_TEXT(nanonis.z_signal, "z_signal", "nanonis", "Z (m)", kNanonis, "the signal (Signals.NamesGet) of the tip's Z"),
      RIG_TEXT(nanonis.deflection_signal, "deflection_signal", "nanonis", "Deflection (V)", kNanonis,
               "the signal of the deflection amplifier's output"),
      RIG_NUM(nanonis.z_sign, "nanonis_z_sign", "nanonis", "1", -1, 1, -1, kNanonis,
              "slave z = this * Nanonis Z: -1 when Nanonis Z grows away from the sample (its withdraw goes up)"),
      RIG_NUM(nanonis.reply_timeout_s, "reply_timeout_s", "nanonis", "s", 1e-3, 10, 0.1, kNanonis,
              "a reply that has not come after this is a fault (the slave withdraws)"),
      RIG_NUM(nanonis.min_io_rate_hz, "min_io_rate_hz", "nanonis", "Hz", 1, 1e5, 50, kNanonis,
              "a link slower than this over half a second is a fault (the model cannot be kept in step)"),
      RIG_INT(nanonis.oscilloscope_channel, "oscilloscope_channel", "nanonis", 0, 15, 0, kNanonis,
              "OsciHR channel index of the deflection (thermal calibration)"),
      // ------------------------------------------------------------ bridge (Eq. 3.2)
      RIG_NUM(bridge.gain_1, "bridge_gain_1", "bridge", "1", 1e-3, 1e6, 100, kBoth, "G1 of Eq. 3.2 (100, Sec. 3.1)"),
      RIG_NUM(bridge.gain_2, "bridge_gain_2", "bridge", "1", 1e-3, 1e6, 100, kBoth, "G2 of Eq. 3.2 (100, Sec. 3.1)"),
      RIG_CAL(bridge.offset_V, "bridge_offset_V", "bridge", "V", -10, 10, 0, kBoth,
              "V_off of Eq. 3.2: written to offset_channel, else added in software (calibrate deflection)"),
      RIG_CAL(bridge.sensitivity_m_per_V, "deflection_sensitivity_m_per_V", "bridge", "m/V", 1e-12, 1e-3, 0.033e-6,
              kBoth, "S of Eq. 3.2 (0.033 um/V, Sec. 5.1.1; calibrate deflection, Fig. 3.5)"),
      RIG_NUM(bridge.amplifier_limit_V, "amplifier_limit_V", "bridge", "V", 0.1, 100, 10, kBoth,
              "the amplifier output saturates at +-this (Sec. 7.5.4)"),
      // ------------------------------------------------------------ cantilever
      RIG_TEXT_ROW(cantilever_name, "cantilever_name", "cantilever", false, "unnamed", kBoth, true,
                   "the cantilever the calibrations belong to"),
      RIG_CAL(k_c_N_per_m, "cantilever_stiffness_N_per_m", "cantilever", "N/m", 1e-3, 1e4, 8, kBoth,
              "k_c (8 N/m, Sec. 6.7.1; calibrate spring-constant)"),
      // ------------------------------------------------------------ safety
      RIG_NUM(limits.z_slew_m_per_s, "z_slew_limit_m_per_s", "safety", "m/s", 1e-9, 1, 50e-6, kBoth,
              "fastest z reference change the slave sends (below the stage's own)"),
      RIG_NUM(limits.xy_slew_m_per_s, "xy_slew_limit_m_per_s", "safety", "m/s", 1e-9, 1, 20e-6, kBoth,
              "fastest x, y reference change the slave sends"),
      RIG_NUM(limits.travel_margin_m, "travel_margin_m", "safety", "m", 0, 1e-3, 1e-6, kBoth,
              "soft range: the travel shrunk by this at both ends"),
      RIG_NUM(limits.beyond_contact_m, "soft_limit_beyond_contact_m", "safety", "m", 1e-9, 1e-4, 0.4e-6, kBoth,
              "z never goes further toward the sample than this past the contact the approach found"),
      RIG_NUM(limits.retreat_distance_m, "retreat_distance_m", "safety", "m", 1e-9, 1e-3, 2e-6, kBoth,
              "a fault retracts z this far from the last safe reference"),
      RIG_NUM(limits.retreat_speed_m_per_s, "retreat_speed_m_per_s", "safety", "m/s", 1e-9, 1, 20e-6, kBoth,
              "at this speed"),
      // ------------------------------------------------------------ approach
      RIG_NUM(approach.speed_m_per_s, "approach_speed_m_per_s", "approach", "m/s", 1e-9, 1e-3, 1e-6, kBoth,
              "the approach's z speed toward the sample for the contact's position (ten times this first)"),
      RIG_NUM(approach.max_travel_m, "approach_max_travel_m", "approach", "m", 1e-9, 1e-3, 20e-6, kBoth,
              "the approach gives up after this much travel"),
      RIG_NUM(approach.contact_threshold_V, "contact_threshold_V", "approach", "V", 1e-4, 10, 0.25, kBoth,
              "a deflection change from the free baseline larger than this is contact"),
  };
  return schema;
}

#undef RIG_AXIS
#undef RIG_CHOICE
#undef RIG_TEXT
#undef RIG_TEXT_ROW
#undef RIG_REQ_NUM
#undef RIG_REQ_INT
#undef RIG_INT
#undef RIG_CAL
#undef RIG_NUM
#undef RIG_GETSET

const RigKey* find_key(std::string_view key) {
  for (const auto& k : rig_schema())
    if (key == k.key) return &k;
  return nullptr;
}

physics::KeyRule rule_of(const RigKey& k) { return {k.key, k.type, k.unit, k.min, k.max, &k.choices}; }

const char* kind_name(unsigned kinds) { return kinds == kComedi ? "comedi" : kinds == kNanonis ? "nanonis" : "any"; }

[[noreturn]] void unknown_key(const std::string& origin, const std::string& key, const json::Value& value) {
  std::vector<std::string_view> keys;
  for (const auto& k : rig_schema()) keys.push_back(k.key);
  throw InputError(origin + ": unknown key '" + key + "' = " + physics::shown_value(value) +
                   " (not a rig key; docs/rig.md lists the keys" + physics::did_you_mean(key, keys) + ")");
}

void set_value(RigConfig& r, const RigKey& k, const json::Value& v, const std::string& origin) {
  if (k.type == KeyType::text)
    k.set_text(r, physics::checked_text(rule_of(k), v, origin));
  else
    k.set(r, physics::checked_value(rule_of(k), v, origin));
}

void set_default(RigConfig& r, const RigKey& k) {
  if (k.type == KeyType::text)
    k.set_text(r, k.default_text);
  else
    k.set(r, k.default_number);
}

std::string num(double x) { return json::format_number(x); }

// Checks across keys: subdevices and ranges shared by a group of channels,
// distinct channels, non-zero conversions.
void cross_checks(RigConfig& r, const std::string& origin) {
  if (r.kind != RigKind::comedi) return;
  const DaqChannel ao = r.axes[0].reference, ai = r.axes[0].sensor;
  for (auto& a : r.axes) {
    a.reference.subdevice = ao.subdevice, a.reference.range = ao.range, a.reference.aref = DaqAref::ground;
    a.sensor.subdevice = ai.subdevice, a.sensor.range = ai.range, a.sensor.aref = r.deflection.aref;
    const char* bad = a.reference_m_per_V == 0 ? "_reference_m_per_V" : a.sensor_m_per_V == 0 ? "_sensor_m_per_V" : nullptr;
    if (bad) {
      const char* axis = &a == &r.axes[0] ? "x" : &a == &r.axes[1] ? "y" : "z";
      throw InputError(origin + ": key '" + axis + bad + "' = 0 is out of range (allowed range [-0.001, 0.001] m/V, not 0)");
    }
  }
  r.deflection.subdevice = ai.subdevice;
  r.has_offset_channel = r.offset.channel >= 0;
  r.offset.subdevice = ao.subdevice, r.offset.range = ao.range, r.offset.aref = DaqAref::ground;
  const auto distinct = [&](std::vector<std::pair<const char*, int>> channels, const char* what) {
    for (std::size_t i = 0; i < channels.size(); ++i)
      for (std::size_t j = i + 1; j < channels.size(); ++j)
        if (channels[i].second >= 0 && channels[i].second == channels[j].second)
          throw InputError(origin + ": key '" + channels[j].first + "' = " + std::to_string(channels[j].second) +
                           " is the " + what + " channel of '" + channels[i].first + "' already");
  };
  distinct({{"x_reference_channel", r.axes[0].reference.channel},
            {"y_reference_channel", r.axes[1].reference.channel},
            {"z_reference_channel", r.axes[2].reference.channel},
            {"offset_channel", r.offset.channel}},
           "D/A");
  distinct({{"x_sensor_channel", r.axes[0].sensor.channel},
            {"y_sensor_channel", r.axes[1].sensor.channel},
            {"z_sensor_channel", r.axes[2].sensor.channel},
            {"deflection_channel", r.deflection.channel}},
           "A/D");
}

void check_top_keys(const json::Value& doc, const std::string& origin, std::initializer_list<const char*> allowed) {
  if (!doc.is_object()) throw InputError(origin + ": expected a JSON object {\"values\": {...}, ...}");
  for (const auto& [k, v] : doc.as_object())
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }) == allowed.end()) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(origin + ": unknown top-level key '" + k + "' = " + physics::shown_value(v) + " (allowed: " + list + ")");
    }
}

const json::Value& values_of(const json::Value& doc, const std::string& origin) {
  const json::Value* values = doc.find("values");
  if (!values || !values->is_object()) throw InputError(origin + ": missing required key 'values' (an object of key: value)");
  return *values;
}

}  // namespace

RigConfig rig_from_json(const json::Value& doc, const std::string& origin) {
  check_top_keys(doc, origin, {"rig", "source", "notes", "values"});
  const json::Value& values = values_of(doc, origin);
  std::map<std::string, const json::Value*> given;
  for (const auto& [k, v] : values.as_object()) {
    if (!find_key(k)) unknown_key(origin, k, v);
    given[k] = &v;
  }
  RigConfig r;
  r.origin = origin;
  // The kind first: it says which keys apply.
  const RigKey& kind = *find_key("kind");
  if (!given.count("kind"))
    throw InputError(origin + ": missing required key 'kind' (value: none; allowed: " + physics::allowed_text(rule_of(kind)) +
                     "; " + kind.doc + ")");
  set_value(r, kind, *given["kind"], origin);
  const unsigned mine = r.kind == RigKind::comedi ? kComedi : kNanonis;
  for (const auto& k : rig_schema()) {
    if (&k == &kind) continue;
    auto it = given.find(k.key);
    if (!(k.kinds & mine)) {
      if (it != given.end())
        throw InputError(origin + ": key '" + k.key + "' = " + physics::shown_value(*it->second) + " applies to " +
                         kind_name(k.kinds) + " rigs only (this rig's kind is " + kind_name(mine) + ")");
      continue;
    }
    if (it != given.end()) {
      set_value(r, k, *it->second, origin);
    } else if (k.required) {
      throw InputError(origin + ": missing required key '" + k.key + "' (value: none; allowed " +
                       physics::allowed_text(rule_of(k)) + "; " + k.doc + ")");
    } else {
      set_default(r, k);
    }
  }
  cross_checks(r, origin);
  if (const json::Value* n = doc.find("rig")) r.name = n->is_string() ? n->as_string() : "";
  if (const json::Value* s = doc.find("source")) r.source = s->is_string() ? s->as_string() : "";
  r.notes = physics::string_list(doc.find("notes"), origin, "notes");
  return r;
}

RigConfig rig_schema_defaults() {
  RigConfig r;
  for (const auto& k : rig_schema())
    if (k.kinds == kBoth && !k.required) set_default(r, k);
  return r;
}

void apply_calibration(RigConfig& r, const json::Value& doc, const std::string& origin) {
  check_top_keys(doc, origin, {"calibration", "rig", "cantilever", "date", "data", "values"});
  const json::Value& values = values_of(doc, origin);
  for (const auto& [key, v] : values.as_object()) {
    const RigKey* k = find_key(key);
    if (!k) unknown_key(origin, key, v);
    if (!k->calibrated)
      throw InputError(origin + ": key '" + key + "' = " + physics::shown_value(v) +
                       " is not a calibrated value (a calibration holds the cantilever, k_c, S, V_off, settling)");
    set_value(r, *k, v, origin);
  }
  r.calibration_file = origin;
  if (const json::Value* d = doc.find("date"); d && d->is_string()) r.calibration_date = d->as_string();
}

std::string calibration_path_for(const std::string& rig_path) {
  std::filesystem::path p(rig_path);
  return (p.parent_path() / (p.stem().string() + ".cal.json")).string();
}

RigConfig load_rig(const std::string& path, const std::string& calibration) {
  RigConfig r = rig_from_json(json::parse_file(path), path);
  const std::string cal = calibration.empty() ? calibration_path_for(path) : calibration;
  if (!calibration.empty() || std::filesystem::exists(cal)) apply_calibration(r, json::parse_file(cal), cal);
  return r;
}

json::Value calibration_document(const RigConfig& r, const std::vector<std::string>& keys, const std::string& date) {
  json::Value doc;
  doc["calibration"] = "telenano";
  doc["rig"] = r.name;
  doc["cantilever"] = r.cantilever_name;
  doc["date"] = date;
  json::Value values = json::Object{};
  for (const auto& key : keys) {
    const RigKey* k = find_key(key);
    if (!k || !k->calibrated) throw InputError("calibration: '" + key + "' is not a calibrated rig key");
    if (k->type == KeyType::text)
      values[key] = k->get_text(r);
    else
      values[key] = k->get(r);
  }
  doc["values"] = values;
  return doc;
}

std::vector<std::string> rig_keys() {
  std::vector<std::string> out;
  for (const auto& k : rig_schema()) out.emplace_back(k.key);
  return out;
}

std::string rig_schema_markdown() {
  std::ostringstream out;
  out << "| key | kind | group | unit | allowed | default | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const auto& k : rig_schema()) {
    std::string def;
    if (k.required)
      def = "**required**";
    else if (k.type == KeyType::choice)
      def = k.choices[static_cast<std::size_t>(k.default_number)];
    else if (k.type == KeyType::text)
      def = std::string(k.default_text).empty() ? "-" : k.default_text;
    else
      def = num(k.default_number);
    std::string allowed = k.type == KeyType::choice  ? physics::choices_text(rule_of(k))
                          : k.type == KeyType::text ? "text"
                                                    : "[" + num(k.min) + ", " + num(k.max) + "]";
    out << "| `" << k.key << "` | " << kind_name(k.kinds) << " | " << k.group << " | " << (k.unit[0] ? k.unit : "-")
        << " | " << allowed << " | " << def << " | " << k.doc << " |\n";
  }
  return out.str();
}

}  // namespace telenano::haptics

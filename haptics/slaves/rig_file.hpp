// A rig file: what the slave needs to know about the hardware behind it
// (docs/rig.md). JSON, validated like the parameter sets (one row per key
// with its unit, range and doc, physics/params/key_rules.hpp; one-line errors
// naming the file, the key, the value and what is allowed; "did you mean"):
//
//   {"rig": "thesis-daq", "source": "thesis Ch. 3 ...", "notes": [...],
//    "values": {"kind": "comedi", "device": "/dev/comedi0", "z_reference_channel": 2, ...}}
//
// kind "comedi": the thesis' own rig (Ch. 3) on a DAQ board: the device,
// the D/A and A/D subdevices, one D/A channel per stage axis (the P-762.3L
// controller's position reference), one A/D channel per LVDT monitor and
// one for the bridge amplifier's output, optionally a D/A channel for the
// amplifier's offset input V_off; the volts-to-metres of every axis; the
// bridge constants of Eq. 3.2 (G1, G2, V_off, S). kind "nanonis": a SPECS
// Nanonis controller over TCP (the signal names, the reply timeout).
// Both: the cantilever (name, k_c), the slave's own safety limits (below
// the controller's: slew rates, a soft z range, the soft limit past the
// approach's contact, the retreat) and the approach.
//
// A calibration file (calibrate --save, haptics/calibration) holds rig keys
// too (the calibrated k_c, S, V_off, settling times) with the date and the
// cantilever's name; it is applied over the rig file (RIG.cal.json next to
// RIG.json is found by itself).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "haptics/slaves/daq.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

enum class RigKind { comedi, nanonis };

struct RigAxis {
  DaqChannel reference, sensor;
  double reference_m_per_V = 0;  // stage input: metres per volt of the D/A
  double sensor_m_per_V = 0;     // LVDT monitor: metres per volt at the A/D
  double settling_time_s = 0;    // calibrated step settling (0: not calibrated)
  double overshoot = 0;          // calibrated step overshoot (fraction)
};

// Eq. 3.2: zeta = S G2 (G1 V_out + V_off); the A/D reads V = G2 (G1 V_out + V_off_hw).
struct BridgeConstants {
  double gain_1 = 0, gain_2 = 0;       // G1, G2
  double offset_V = 0;                 // V_off
  double sensitivity_m_per_V = 0;      // S
  double amplifier_limit_V = 0;        // the amplifier saturates at +-this
};

struct SlaveSafetyLimits {
  double z_slew_m_per_s = 0, xy_slew_m_per_s = 0;
  double travel_margin_m = 0;              // soft range = travel shrunk by this at both ends
  double beyond_contact_m = 0;             // soft limit: this far past the approach's contact
  double retreat_distance_m = 0, retreat_speed_m_per_s = 0;
};

struct ApproachConfig {
  double speed_m_per_s = 0;
  double max_travel_m = 0;
  double contact_threshold_V = 0;          // deflection change that means contact
};

struct NanonisRigConfig {
  std::string z_signal, deflection_signal;
  double z_sign = 0;              // slave z = z_sign * Nanonis Z (Nanonis Z grows away from the sample)
  double reply_timeout_s = 0;     // a reply later than this is a fault
  double min_io_rate_hz = 0;      // a link slower than this (over 0.5 s) is a fault
  int oscilloscope_channel = 0;   // OsciHR input for the thermal calibration
};

// Every value's default is its schema row's (rig_file.cpp), not these zeros.
struct RigConfig {
  std::string name, source, origin;        // origin: the file (messages)
  std::vector<std::string> notes;
  RigKind kind = RigKind::comedi;
  // comedi
  std::string device, daq_calibration;
  std::array<RigAxis, 3> axes;               // x, y, z
  DaqChannel deflection;
  DaqChannel offset;                         // V_off output (used when has_offset_channel)
  bool has_offset_channel = false;
  double stage_travel_m = 0;                 // each axis moves over [0, travel] in stage coordinates
  // nanonis
  NanonisRigConfig nanonis;
  // both
  BridgeConstants bridge;
  std::string cantilever_name;
  double k_c_N_per_m = 0;
  SlaveSafetyLimits limits;
  ApproachConfig approach;
  // The calibration applied (empty: none).
  std::string calibration_file, calibration_date;
};

// Reads and validates a rig file, then the calibration file (`calibration`
// given, or RIG.cal.json next to it when present; "" and no file: none).
RigConfig load_rig(const std::string& path, const std::string& calibration = "");
RigConfig rig_from_json(const json::Value& doc, const std::string& origin);
// The schema's defaults of the keys every rig kind has (safety limits,
// approach): for a slave with no rig file of its own here (net://, whose
// server keeps its own safety).
RigConfig rig_schema_defaults();
// Applies a calibration document over `rig` (its values are rig keys).
void apply_calibration(RigConfig& rig, const json::Value& doc, const std::string& origin);
// Where calibrate --save writes for a rig file: RIG.cal.json beside RIG.json.
std::string calibration_path_for(const std::string& rig_path);
// A calibration document: {"calibration": "telenano", "rig", "cantilever",
// "date", "values": {key: value}} with the given rig keys from `rig`.
json::Value calibration_document(const RigConfig& rig, const std::vector<std::string>& keys, const std::string& date);

// The rig keys as a Markdown table (docs/rig.md embeds it).
std::string rig_schema_markdown();
// Every key of the schema (tests, docs).
std::vector<std::string> rig_keys();

}  // namespace telenano::haptics

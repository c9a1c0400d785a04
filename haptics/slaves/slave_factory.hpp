// Which slave a command drives (docs/rig.md), from the --slave text:
//   sim                      the Nano Simulator in process (the default)
//   comedi:RIG.json          the thesis' DAQ rig described by a rig file
//                            (device "sim" in it: the simulated board)
//   comedi:sim               the simulated board wired as the thesis rig
//                            (assets/rigs/thesis-daq-sim.json)
//   nanonis://HOST:PORT      a Nanonis controller (or telenano rig-sim)
//   net://HOST:PORT          a telenano slave-serve across the network link
//                            (opened by the link, haptics/link; docs/network.md)
// followed by optional ?key=value&... : rig=RIG.json (the rig file of a
// nanonis slave; default assets/rigs/nanonis.json) and cal=CAL.json (the
// calibration to apply; default RIG.cal.json beside the rig file, none for
// the shipped ones).
#pragma once

#include <memory>
#include <string>

#include "haptics/slaves/dry_run.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "haptics/slaves/rig_file.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "physics/params/params.hpp"

namespace telenano::haptics {

enum class SlaveKind { sim, comedi, nanonis, net };

struct SlaveSpec {
  SlaveKind kind = SlaveKind::sim;
  std::string text;         // as given
  std::string rig_path;     // comedi:PATH or ?rig=PATH ("" for the shipped rig file)
  bool shipped_rig = false; // the rig file is one of assets/rigs (comedi:sim, nanonis without rig=)
  std::string host;
  int port = 0;
  std::string calibration;  // ?cal=PATH
};

// "sim | comedi:RIG.json | comedi:sim | nanonis://HOST:PORT[?rig=RIG.json&cal=CAL.json] | net://HOST:PORT"
const char* slave_spec_help();
// telenano::InputError with one line for a malformed text.
SlaveSpec parse_slave_spec(const std::string& text);
// "sim", "comedi", "nanonis", "net".
const char* slave_kind_name(SlaveKind kind);

struct SlaveSetup {
  const physics::Params* params = nullptr;  // the nominal set: the sim slave's, a local model's
  NanoSimulatorOptions sim;                 // the sim slave's options (and a local model's)
  physics::Params truth;                    // the simulated board's hidden truth
  double simulated_gap_m = 2e-6;            // the simulated board's tip starts this far above its sample
  std::uint64_t simulated_seed = 7;         // and its noise seed
  DryRunLog* dry_run = nullptr;             // not owned
  // > 0: the rig's slew limits are lifted to this (calibrate stage steps,
  // with the tip retracted from the surface first).
  double slew_override_m_per_s = 0;
};

struct OpenedSlave {
  std::unique_ptr<SlaveDevice> device;
  RigConfig rig;            // the rig file with its calibration (comedi, nanonis)
  bool has_rig = false;
};

// Opens the slave (not net://: the link opens that one, telenano::InputError
// here); `rig_path` is the rig file to use (the shipped one
// resolved by the caller for comedi:sim and a nanonis slave without rig=).
// telenano::InputError (one line) when it cannot.
OpenedSlave open_slave(const SlaveSpec& spec, const std::string& rig_path, const SlaveSetup& setup);
// The rig file of a comedi or nanonis spec with its calibration (a shipped
// rig file takes only an explicit cal=), checked to be of the spec's kind;
// what open_slave loads. telenano::InputError (one line) when it cannot.
RigConfig load_slave_rig(const SlaveSpec& spec, const std::string& rig_path);

}  // namespace telenano::haptics

// The Comedi backend (compiled only with comedilib; see haptics/CMakeLists.txt).
#include "haptics/devices/comedi_device.hpp"

#include <comedilib.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace telenano::haptics {

bool comedi_backend_compiled() { return true; }

namespace {

unsigned aref_code(const std::string& aref) {
  if (aref == "common") return AREF_COMMON;
  if (aref == "diff") return AREF_DIFF;
  if (aref == "other") return AREF_OTHER;
  return AREF_GROUND;
}

// One channel with its conversion between raw samples and volts.
struct Channel {
  ComediChannelConfig config;
  unsigned aref = AREF_GROUND;
  comedi_range* range = nullptr;
  lsampl_t maxdata = 0;
  bool use_polynomial = false;
  comedi_polynomial_t polynomial{};
};

// Prepare a channel: range table and, when asked for, a calibration polynomial.
bool setup_channel(comedi_t* dev, const ComediChannelConfig& config, comedi_conversion_direction direction,
                   const comedi_calibration_t* softcal, bool hardware, Channel& out, std::string& why_not,
                   const char* what) {
  out.config = config;
  out.aref = aref_code(config.aref);
  const int n_sub = comedi_get_n_subdevices(dev);
  if (config.subdevice >= n_sub) {
    why_not = std::string(what) + ": subdevice " + std::to_string(config.subdevice) + " does not exist (board has " +
              std::to_string(n_sub) + ")";
    return false;
  }
  const unsigned sub = static_cast<unsigned>(config.subdevice), chan = static_cast<unsigned>(config.channel);
  const int n_chan = comedi_get_n_channels(dev, sub);
  if (n_chan < 0 || config.channel >= n_chan) {
    why_not = std::string(what) + ": channel " + std::to_string(config.channel) + " does not exist on subdevice " +
              std::to_string(config.subdevice);
    return false;
  }
  out.range = comedi_get_range(dev, sub, chan, static_cast<unsigned>(config.range));
  out.maxdata = comedi_get_maxdata(dev, sub, chan);
  if (!out.range || out.maxdata == 0) {
    why_not = std::string(what) + ": range " + std::to_string(config.range) + " is not available";
    return false;
  }
  if (softcal) {
    out.use_polynomial = comedi_get_softcal_converter(sub, chan, static_cast<unsigned>(config.range), direction, softcal,
                                                      &out.polynomial) == 0;
    if (!out.use_polynomial) {
      why_not = std::string(what) + ": the calibration file has no entry for this channel and range";
      return false;
    }
  } else if (hardware) {
    out.use_polynomial = comedi_get_hardcal_converter(dev, sub, chan, static_cast<unsigned>(config.range), direction,
                                                      &out.polynomial) == 0;
  }
  return true;
}

class ComediMasterDevice final : public MasterDevice {
 public:
  ComediMasterDevice(comedi_t* dev, const ComediMasterConfig& config, Channel position, Channel force, Channel motor)
      : dev_(dev), config_(config), position_(position), force_(force), motor_(motor) {
    specs_ = linear_motor_specs(config_.arm, "linear-motor (comedi " + config_.device + ")", false);
    zero_output();
  }
  ~ComediMasterDevice() override {
    zero_output();
    comedi_close(dev_);
  }

  const MasterSpecs& specs() const override { return specs_; }

  // A/D: a failed read gives NaN, which the safety layer turns into a fault.
  MasterSample read() noexcept override {
    MasterSample s;
    s.position_m = read_si(position_);
    s.operator_force_N = read_si(force_);
    last_x_m_ = s.position_m;
    return s;
  }

  void command_force(double force_N) noexcept override { write_force(force_N); }

  // The position loop of Eq. 4.5 in software: E_a = G (x_ref - x).
  void command_position(double x_ref_m) noexcept override {
    const LinearMotorParams& arm = config_.arm;
    write_force(arm.force_constant_N_per_V * arm.G_V_per_m * (x_ref_m - last_x_m_));
  }

  void zero_output() noexcept override { write_force(0.0); }
  void advance(double, double) noexcept override {}
  double motor_force_N() const noexcept override { return motor_force_N_; }

 private:
  double read_si(const Channel& c) noexcept {
    lsampl_t raw = 0;
    if (comedi_data_read(dev_, static_cast<unsigned>(c.config.subdevice), static_cast<unsigned>(c.config.channel),
                         static_cast<unsigned>(c.config.range), c.aref, &raw) < 0)
      return std::numeric_limits<double>::quiet_NaN();
    const double volts = c.use_polynomial ? comedi_to_physical(raw, &c.polynomial) : comedi_to_phys(raw, c.range, c.maxdata);
    return c.config.si_per_V * volts + c.config.offset;
  }

  void write_force(double force_N) noexcept {
    const LinearMotorParams& arm = config_.arm;
    if (!std::isfinite(force_N)) force_N = 0;
    force_N = std::clamp(force_N, -arm.max_force_N(), arm.max_force_N());
    const double volts = std::clamp(motor_.config.si_per_V * force_N + motor_.config.offset, motor_.range->min,
                                    motor_.range->max);
    const lsampl_t raw = motor_.use_polynomial ? comedi_from_physical(volts, &motor_.polynomial)
                                               : comedi_from_phys(volts, motor_.range, motor_.maxdata);
    if (comedi_data_write(dev_, static_cast<unsigned>(motor_.config.subdevice), static_cast<unsigned>(motor_.config.channel),
                          static_cast<unsigned>(motor_.config.range), motor_.aref, raw) >= 0)
      motor_force_N_ = force_N;
  }

  comedi_t* dev_;
  ComediMasterConfig config_;
  Channel position_, force_, motor_;
  MasterSpecs specs_;
  double last_x_m_ = 0, motor_force_N_ = 0;
};

}  // namespace

std::unique_ptr<MasterDevice> open_comedi_master(const ComediMasterConfig& config, std::string& why_not) {
  const auto nodes = comedi_device_nodes();
  if (nodes.empty()) {
    why_not = "no /dev/comedi* device node: no DAQ board is attached (or its driver is not loaded)";
    return nullptr;
  }
  if (std::find(nodes.begin(), nodes.end(), config.device) == nodes.end()) {
    std::string list;
    for (const auto& n : nodes) list += (list.empty() ? "" : ", ") + n;
    why_not = config.device + " does not exist (present: " + list + ")";
    return nullptr;
  }
  comedi_t* dev = comedi_open(config.device.c_str());
  if (!dev) {
    why_not = config.device + ": " + comedi_strerror(comedi_errno());
    return nullptr;
  }
  comedi_calibration_t* softcal = nullptr;
  const bool hardware = config.calibration == "hardware";
  if (config.calibration != "hardware" && config.calibration != "none") {
    softcal = comedi_parse_calibration_file(config.calibration.c_str());
    if (!softcal) {
      why_not = config.calibration + ": cannot read the Comedi calibration file";
      comedi_close(dev);
      return nullptr;
    }
  }
  Channel position, force, motor;
  const bool ok = setup_channel(dev, config.position, COMEDI_TO_PHYSICAL, softcal, hardware, position, why_not, "position") &&
                  setup_channel(dev, config.force, COMEDI_TO_PHYSICAL, softcal, hardware, force, why_not, "force") &&
                  setup_channel(dev, config.motor, COMEDI_FROM_PHYSICAL, softcal, hardware, motor, why_not, "motor");
  if (softcal) comedi_cleanup_calibration(softcal);
  if (!ok) {
    why_not = config.device + ": " + why_not;
    comedi_close(dev);
    return nullptr;
  }
  return std::make_unique<ComediMasterDevice>(dev, config, position, force, motor);
}

}  // namespace telenano::haptics

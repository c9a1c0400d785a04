// The Comedi Daq (compiled only with comedilib; comedi_daq_stub.cpp otherwise).
#include "haptics/slaves/comedi_daq.hpp"

#include <comedilib.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "haptics/devices/comedi_device.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

namespace {

unsigned aref_code(DaqAref a) {
  switch (a) {
    case DaqAref::common: return AREF_COMMON;
    case DaqAref::diff: return AREF_DIFF;
    case DaqAref::other: return AREF_OTHER;
    case DaqAref::ground: break;
  }
  return AREF_GROUND;
}

DaqSubdeviceKind kind_of(int type) {
  if (type == COMEDI_SUBD_AI) return DaqSubdeviceKind::analog_input;
  if (type == COMEDI_SUBD_AO) return DaqSubdeviceKind::analog_output;
  return DaqSubdeviceKind::other;
}

// A channel with its conversion, looked up once (prepare()).
struct Prepared {
  DaqChannel channel;
  comedi_range* range = nullptr;
  lsampl_t maxdata = 0;
  bool polynomial = false;
  comedi_polynomial_t poly{};
};

class ComediDaq final : public Daq {
 public:
  ComediDaq(comedi_t* dev, std::string device, comedi_calibration_t* softcal, bool hardware)
      : dev_(dev), softcal_(softcal), hardware_(hardware) {
    info_.device = std::move(device);
    info_.driver = comedi_get_driver_name(dev_);
    info_.board = comedi_get_board_name(dev_);
    const int n = comedi_get_n_subdevices(dev_);
    for (int s = 0; s < n; ++s) {
      DaqSubdeviceInfo sub;
      const unsigned us = static_cast<unsigned>(s);
      sub.kind = kind_of(comedi_get_subdevice_type(dev_, us));
      sub.channels = std::max(0, comedi_get_n_channels(dev_, us));
      sub.maxdata = sub.channels > 0 ? comedi_get_maxdata(dev_, us, 0) : 0;
      const int nr = sub.channels > 0 ? comedi_get_n_ranges(dev_, us, 0) : 0;
      for (int r = 0; r < nr; ++r)
        if (const comedi_range* cr = comedi_get_range(dev_, us, 0, static_cast<unsigned>(r)))
          sub.ranges.push_back({cr->min, cr->max});
      info_.subdevices.push_back(sub);
    }
  }
  ~ComediDaq() override {
    if (softcal_) comedi_cleanup_calibration(softcal_);
    comedi_close(dev_);
  }

  const DaqBoardInfo& info() const override { return info_; }

  void prepare(const std::vector<DaqChannel>& channels) override {
    for (const DaqChannel& c : channels) {
      if (find(c)) continue;
      Prepared p;
      p.channel = c;
      const unsigned sub = unsigned(c.subdevice), chan = unsigned(c.channel), range = unsigned(c.range);
      p.range = comedi_get_range(dev_, sub, chan, range);
      p.maxdata = comedi_get_maxdata(dev_, sub, chan);
      if (!p.range || p.maxdata == 0)
        throw InputError(info_.device + ": subdevice " + std::to_string(c.subdevice) + " channel " +
                         std::to_string(c.channel) + " has no range " + std::to_string(c.range));
      const auto direction = info_.subdevices[std::size_t(c.subdevice)].kind == DaqSubdeviceKind::analog_output
                                 ? COMEDI_FROM_PHYSICAL
                                 : COMEDI_TO_PHYSICAL;
      if (softcal_) {
        p.polynomial = comedi_get_softcal_converter(sub, chan, range, direction, softcal_, &p.poly) == 0;
        if (!p.polynomial)
          throw InputError(info_.device + ": the calibration file has no entry for subdevice " +
                           std::to_string(c.subdevice) + " channel " + std::to_string(c.channel) + " range " +
                           std::to_string(c.range));
      } else if (hardware_) {
        p.polynomial = comedi_get_hardcal_converter(dev_, sub, chan, range, direction, &p.poly) == 0;
      }
      prepared_.push_back(p);
    }
  }

  bool write_V(const DaqChannel& c, double volts) noexcept override {
    const Prepared* p = find(c);
    if (!p || !std::isfinite(volts)) return false;
    volts = std::clamp(volts, p->range->min, p->range->max);
    const lsampl_t raw = p->polynomial ? comedi_from_physical(volts, &p->poly) : comedi_from_phys(volts, p->range, p->maxdata);
    return comedi_data_write(dev_, unsigned(c.subdevice), unsigned(c.channel), unsigned(c.range), aref_code(c.aref),
                             std::min(raw, p->maxdata)) >= 0;
  }

  bool read_V(const DaqChannel* channels, std::size_t n, double* volts) noexcept override {
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) {
      const DaqChannel& c = channels[i];
      const Prepared* p = find(c);
      lsampl_t raw = 0;
      if (!p || comedi_data_read(dev_, unsigned(c.subdevice), unsigned(c.channel), unsigned(c.range),
                                 aref_code(c.aref), &raw) < 0) {
        volts[i] = std::numeric_limits<double>::quiet_NaN();
        ok = false;
        continue;
      }
      volts[i] = p->polynomial ? comedi_to_physical(raw, &p->poly) : comedi_to_phys(raw, p->range, p->maxdata);
    }
    return ok;
  }

  // A board-timed acquisition (a Comedi command) of one channel.
  void read_burst(const DaqChannel& c, double rate_hz, std::size_t n, double* volts) override {
    prepare({c});
    const Prepared* p = find(c);
    const unsigned sub = unsigned(c.subdevice);
    const unsigned period_ns = static_cast<unsigned>(std::lround(1e9 / rate_hz));
    comedi_cmd cmd{};
    unsigned chanlist[1] = {CR_PACK(unsigned(c.channel), unsigned(c.range), aref_code(c.aref))};
    if (comedi_get_cmd_generic_timed(dev_, sub, &cmd, 1, period_ns) < 0)
      throw InputError(info_.device + ": subdevice " + std::to_string(c.subdevice) + " cannot stream: " +
                       comedi_strerror(comedi_errno()));
    cmd.chanlist = chanlist;
    cmd.chanlist_len = 1;
    cmd.stop_src = TRIG_COUNT;
    cmd.stop_arg = static_cast<unsigned>(n);
    for (int i = 0; i < 2; ++i) comedi_command_test(dev_, &cmd);
    if (cmd.scan_begin_src == TRIG_TIMER && cmd.scan_begin_arg != period_ns)
      throw InputError(info_.device + ": the board cannot sample at " + json::format_number(rate_hz) +
                       " Hz (nearest: " + json::format_number(1e9 / cmd.scan_begin_arg) + " Hz)");
    if (comedi_command(dev_, &cmd) < 0)
      throw InputError(info_.device + ": the acquisition did not start: " + std::string(comedi_strerror(comedi_errno())));
    const bool wide = (comedi_get_subdevice_flags(dev_, sub) & SDF_LSAMPL) != 0;
    const std::size_t size = wide ? sizeof(lsampl_t) : sizeof(sampl_t);
    std::vector<unsigned char> bytes(n * size);
    std::size_t got = 0;
    const int fd = comedi_fileno(dev_);
    const double timeout_ms = 2000.0 + 2e3 * double(n) / rate_hz;
    while (got < bytes.size()) {
      pollfd pfd{fd, POLLIN, 0};
      if (::poll(&pfd, 1, static_cast<int>(timeout_ms)) <= 0) {
        comedi_cancel(dev_, sub);
        throw InputError(info_.device + ": the acquisition timed out after " + std::to_string(got / size) + " samples");
      }
      const ssize_t r = ::read(fd, bytes.data() + got, bytes.size() - got);
      if (r <= 0) {
        comedi_cancel(dev_, sub);
        throw InputError(info_.device + ": the acquisition ended after " + std::to_string(got / size) + " samples");
      }
      got += std::size_t(r);
    }
    for (std::size_t i = 0; i < n; ++i) {
      lsampl_t raw = 0;
      if (wide) {
        lsampl_t v;
        std::copy_n(bytes.data() + i * size, size, reinterpret_cast<unsigned char*>(&v));
        raw = v;
      } else {
        sampl_t v;
        std::copy_n(bytes.data() + i * size, size, reinterpret_cast<unsigned char*>(&v));
        raw = v;
      }
      volts[i] = p->polynomial ? comedi_to_physical(raw, &p->poly) : comedi_to_phys(raw, p->range, p->maxdata);
    }
  }

 private:
  const Prepared* find(const DaqChannel& c) const noexcept {
    for (const Prepared& p : prepared_)
      if (p.channel.subdevice == c.subdevice && p.channel.channel == c.channel && p.channel.range == c.range &&
          p.channel.aref == c.aref)
        return &p;
    return nullptr;
  }

  comedi_t* dev_;
  comedi_calibration_t* softcal_;
  bool hardware_;
  DaqBoardInfo info_;
  std::vector<Prepared> prepared_;
};

}  // namespace

std::unique_ptr<Daq> open_comedi_daq(const std::string& device, const std::string& calibration) {
  const auto nodes = comedi_device_nodes();
  if (std::find(nodes.begin(), nodes.end(), device) == nodes.end()) {
    std::string list;
    for (const auto& n : nodes) list += (list.empty() ? "" : ", ") + n;
    throw InputError(device + ": no such Comedi device node (" +
                     (list.empty() ? std::string("none present: no DAQ board attached, or its driver not loaded")
                                   : "present: " + list) +
                     ")");
  }
  comedi_t* dev = comedi_open(device.c_str());
  if (!dev) throw InputError(device + ": " + comedi_strerror(comedi_errno()));
  comedi_calibration_t* softcal = nullptr;
  if (calibration != "hardware" && calibration != "none") {
    softcal = comedi_parse_calibration_file(calibration.c_str());
    if (!softcal) {
      comedi_close(dev);
      throw InputError(calibration + ": cannot read the Comedi calibration file");
    }
  }
  return std::make_unique<ComediDaq>(dev, device, softcal, calibration == "hardware");
}

}  // namespace telenano::haptics

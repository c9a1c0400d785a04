// A data-acquisition board at the level of channels and volts (thesis Ch. 3:
// the 16-bit D/A board that sends the stage its position references, the
// 16-bit, 10 us/channel A/D board that reads the LVDTs and the Wheatstone
// bridge's amplifier). The rig slave (haptics/slaves/daq_rig_slave.hpp) is
// written once against this interface; it runs on a Comedi board
// (comedi_daq.hpp) and on the simulated board (simulated_daq.hpp) alike.
//
// A channel is (subdevice, channel, range index, analog reference), as
// Comedi names them; a range is a span of volts coded on maxdata + 1 steps.
// The board converts between volts and its codes itself: a written value is
// clipped to its range and quantised, a read value comes back as the volts
// of its code (Comedi: the calibration polynomial or the range table).
//
// write_V and read_V run inside the loop tick: noexcept, no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace telenano::haptics {

enum class DaqSubdeviceKind { analog_input, analog_output, other };
enum class DaqAref { ground, common, diff, other };

struct DaqRange {
  double min_V = 0, max_V = 0;
};

struct DaqSubdeviceInfo {
  DaqSubdeviceKind kind = DaqSubdeviceKind::other;
  int channels = 0;
  std::uint32_t maxdata = 0;           // largest code (65535 for 16 bits)
  std::vector<DaqRange> ranges;        // by range index
  double conversion_time_s = 0;        // analog input: per channel (multiplexed)
};

struct DaqBoardInfo {
  std::string device;                  // "/dev/comedi0" or "sim"
  std::string driver, board;
  std::vector<DaqSubdeviceInfo> subdevices;
  bool simulated = false;
};

struct DaqChannel {
  int subdevice = 0, channel = 0, range = 0;
  DaqAref aref = DaqAref::ground;
};

const char* subdevice_kind_name(DaqSubdeviceKind kind);  // "analog input", "analog output", "other"
const char* aref_name(DaqAref aref);                     // "ground", "common", "diff", "other"

// Whether the board has this channel and range on a subdevice of the
// expected kind; if not, which part is wrong and one line saying what the
// board has instead.
struct ChannelCheck {
  enum class Part { ok, subdevice, channel, range } part = Part::ok;
  std::string why;
};
ChannelCheck check_channel(const DaqBoardInfo& board, const DaqChannel& channel, DaqSubdeviceKind expected);
// The range of a checked channel, and one code's step in volts.
const DaqRange& channel_range(const DaqBoardInfo& board, const DaqChannel& channel);
double channel_resolution_V(const DaqBoardInfo& board, const DaqChannel& channel);

// The range-table conversion (what Comedi's comedi_from_phys / comedi_to_phys
// do without a calibration): codes 0..maxdata span [min, max] linearly.
std::uint32_t volts_to_code(double volts, const DaqRange& range, std::uint32_t maxdata) noexcept;
double code_to_volts(std::uint32_t code, const DaqRange& range, std::uint32_t maxdata) noexcept;

class Daq {
 public:
  virtual ~Daq() = default;
  virtual const DaqBoardInfo& info() const = 0;
  // Before the loop: the channels write_V and read_V will be called with
  // (a board looks up their conversions once). Checked channels only.
  virtual void prepare(const std::vector<DaqChannel>& channels) { (void)channels; }
  // One D/A conversion; false on an I/O error.
  virtual bool write_V(const DaqChannel& channel, double volts) noexcept = 0;
  // A/D conversions of n channels in this order, one after the other
  // (conversion_time_s each); false on an I/O error (those values NaN).
  virtual bool read_V(const DaqChannel* channels, std::size_t n, double* volts) noexcept = 0;
  // Off the loop: n board-timed samples of one channel at rate_hz (a
  // streaming acquisition). telenano::InputError when the board cannot
  // sample that fast or the acquisition fails.
  virtual void read_burst(const DaqChannel& channel, double rate_hz, std::size_t n, double* volts) = 0;
  // Let dt pass: the simulated board integrates its analog world; a real one does nothing.
  virtual void advance(double dt_s) noexcept { (void)dt_s; }
};

}  // namespace telenano::haptics

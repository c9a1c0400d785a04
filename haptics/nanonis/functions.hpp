// The Nanonis functions telenano speaks, each written once (the argument
// and return layouts of ../shared/rig/nanonis-tcp-protocol.txt, "Functions")
// and used by both sides: the client (haptics/nanonis/client.hpp, the
// Nanonis slave) writes Args and reads Returns; the server (telenano
// rig-sim, haptics/rigsim) reads Args and writes Returns. Functions without
// return arguments have no Returns (the response holds the error section).
//
//   ZCtrl.ZPosSet  ZPosGet  OnOffSet  OnOffGet  Withdraw  LimitsGet  StatusGet
//   ZCtrl.SetpntSet  SetpntGet
//   FolMe.XYPosSet  XYPosGet  SpeedSet  SpeedGet  Stop
//   Signals.NamesGet  ValsGet
//   Scan.FrameGet  BufferGet  FrameDataGrab
//   OsciHR.ChSet  OversamplSet  SamplesSet  Run  OsciDataGet
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "haptics/nanonis/protocol.hpp"

namespace telenano::nanonis::fn {

// A function with no arguments or no return arguments.
struct Empty {
  void write(Writer&) const {}
  static Empty read(Reader&) { return {}; }
};
// One value of a type (most Get/Set functions).
struct F32 {
  float value = 0;
  void write(Writer& w) const { w.f32(value); }
  static F32 read(Reader& r) { return {r.f32()}; }
};
struct U32 {
  std::uint32_t value = 0;
  void write(Writer& w) const { w.u32(value); }
  static U32 read(Reader& r) { return {r.u32()}; }
};
struct I32 {
  std::int32_t value = 0;
  void write(Writer& w) const { w.i32(value); }
  static I32 read(Reader& r) { return {r.i32()}; }
};
struct U16 {
  std::uint16_t value = 0;
  void write(Writer& w) const { w.u16(value); }
  static U16 read(Reader& r) { return {r.u16()}; }
};

// ---- Z-Controller -------------------------------------------------------------
struct ZPosSet {  // "to change the Z-position of the tip, the Z-controller must be switched OFF"
  static constexpr const char* name = "ZCtrl.ZPosSet";
  using Args = F32;  // Z position (m)
  using Returns = Empty;
};
struct ZPosGet {
  static constexpr const char* name = "ZCtrl.ZPosGet";
  using Args = Empty;
  using Returns = F32;  // Z position (m)
};
struct ZCtrlOnOffSet {
  static constexpr const char* name = "ZCtrl.OnOffSet";
  using Args = U32;  // 0 off, 1 on
  using Returns = Empty;
};
struct ZCtrlOnOffGet {
  static constexpr const char* name = "ZCtrl.OnOffGet";
  using Args = Empty;
  using Returns = U32;
};
struct ZCtrlSetpntSet {
  static constexpr const char* name = "ZCtrl.SetpntSet";
  using Args = F32;
  using Returns = Empty;
};
struct ZCtrlSetpntGet {
  static constexpr const char* name = "ZCtrl.SetpntGet";
  using Args = Empty;
  using Returns = F32;
};
struct ZCtrlWithdraw {  // switches the controller off, then Z to the upper limit of its range
  static constexpr const char* name = "ZCtrl.Withdraw";
  struct Args {
    std::uint32_t wait_until_finished = 0;
    std::int32_t timeout_ms = -1;
    void write(Writer& w) const { w.u32(wait_until_finished).i32(timeout_ms); }
    static Args read(Reader& r) {
      Args a;
      a.wait_until_finished = r.u32();
      a.timeout_ms = r.i32();
      return a;
    }
  };
  using Returns = Empty;
};
struct ZCtrlLimitsGet {
  static constexpr const char* name = "ZCtrl.LimitsGet";
  using Args = Empty;
  struct Returns {
    float high_m = 0, low_m = 0;
    void write(Writer& w) const { w.f32(high_m).f32(low_m); }
    static Returns read(Reader& r) {
      Returns x;
      x.high_m = r.f32();
      x.low_m = r.f32();
      return x;
    }
  };
};
struct ZCtrlStatusGet {  // 1 off, 2 on, 3 hold, 4 switching off, 5 safe tip, 6 withdrawing
  static constexpr const char* name = "ZCtrl.StatusGet";
  using Args = Empty;
  using Returns = U16;
};

// ---- Follow Me ------------------------------------------------------------------
struct FolMeXYPosSet {
  static constexpr const char* name = "FolMe.XYPosSet";
  struct Args {
    double x_m = 0, y_m = 0;
    std::uint32_t wait_end_of_move = 0;
    void write(Writer& w) const { w.f64(x_m).f64(y_m).u32(wait_end_of_move); }
    static Args read(Reader& r) {
      Args a;
      a.x_m = r.f64();
      a.y_m = r.f64();
      a.wait_end_of_move = r.u32();
      return a;
    }
  };
  using Returns = Empty;
};
struct FolMeXYPosGet {
  static constexpr const char* name = "FolMe.XYPosGet";
  using Args = U32;  // wait for newest data
  struct Returns {
    double x_m = 0, y_m = 0;
    void write(Writer& w) const { w.f64(x_m).f64(y_m); }
    static Returns read(Reader& r) {
      Returns x;
      x.x_m = r.f64();
      x.y_m = r.f64();
      return x;
    }
  };
};
struct FolMeSpeed {
  float speed_m_per_s = 0;
  std::uint32_t custom = 0;  // 1: the custom speed, 0: the scan speed
  void write(Writer& w) const { w.f32(speed_m_per_s).u32(custom); }
  static FolMeSpeed read(Reader& r) {
    FolMeSpeed s;
    s.speed_m_per_s = r.f32();
    s.custom = r.u32();
    return s;
  }
};
struct FolMeSpeedSet {
  static constexpr const char* name = "FolMe.SpeedSet";
  using Args = FolMeSpeed;
  using Returns = Empty;
};
struct FolMeSpeedGet {
  static constexpr const char* name = "FolMe.SpeedGet";
  using Args = Empty;
  using Returns = FolMeSpeed;
};
struct FolMeStop {
  static constexpr const char* name = "FolMe.Stop";
  using Args = Empty;
  using Returns = Empty;
};

// ---- Signals --------------------------------------------------------------------
struct SignalsNamesGet {
  static constexpr const char* name = "Signals.NamesGet";
  using Args = Empty;
  struct Returns {  // names size (bytes of the array), names number, names
    std::vector<std::string> names;
    void write(Writer& w) const {
      w.i32(string_array_bytes(names)).i32(static_cast<std::int32_t>(names.size())).strings(names);
    }
    static Returns read(Reader& r) {
      const std::int32_t bytes = r.i32(), count = r.i32();
      const std::size_t start = r.offset();
      Returns x;
      x.names = r.strings(count);
      if (std::int32_t(r.offset() - start) != bytes)
        throw ProtocolError("Signals.NamesGet: the names take " + std::to_string(r.offset() - start) +
                            " bytes, the size says " + std::to_string(bytes));
      return x;
    }
  };
};
struct SignalsValsGet {
  static constexpr const char* name = "Signals.ValsGet";
  struct Args {  // indexes size, indexes, wait for newest data
    std::vector<std::int32_t> indexes;
    std::uint32_t wait_newest = 0;
    void write(Writer& w) const { w.i32(static_cast<std::int32_t>(indexes.size())).i32s(indexes).u32(wait_newest); }
    static Args read(Reader& r) {
      Args a;
      a.indexes = r.i32s(r.i32());
      a.wait_newest = r.u32();
      return a;
    }
  };
  struct Returns {  // values size, values
    std::vector<float> values;
    void write(Writer& w) const { w.i32(static_cast<std::int32_t>(values.size())).f32s(values); }
    static Returns read(Reader& r) { return {r.f32s(r.i32())}; }
  };
};

// ---- Scan -----------------------------------------------------------------------
struct ScanFrameGet {
  static constexpr const char* name = "Scan.FrameGet";
  using Args = Empty;
  struct Returns {
    float center_x_m = 0, center_y_m = 0, width_m = 0, height_m = 0, angle_deg = 0;
    void write(Writer& w) const { w.f32(center_x_m).f32(center_y_m).f32(width_m).f32(height_m).f32(angle_deg); }
    static Returns read(Reader& r) {
      Returns x;
      x.center_x_m = r.f32(), x.center_y_m = r.f32(), x.width_m = r.f32(), x.height_m = r.f32(), x.angle_deg = r.f32();
      return x;
    }
  };
};
struct ScanBufferGet {
  static constexpr const char* name = "Scan.BufferGet";
  using Args = Empty;
  struct Returns {  // number of channels, channel indexes, pixels, lines
    std::vector<std::int32_t> channels;
    std::int32_t pixels = 0, lines = 0;
    void write(Writer& w) const { w.i32(static_cast<std::int32_t>(channels.size())).i32s(channels).i32(pixels).i32(lines); }
    static Returns read(Reader& r) {
      Returns x;
      x.channels = r.i32s(r.i32());
      x.pixels = r.i32();
      x.lines = r.i32();
      return x;
    }
  };
};
struct ScanFrameDataGrab {
  static constexpr const char* name = "Scan.FrameDataGrab";
  struct Args {
    std::uint32_t channel = 0;
    std::uint32_t forward = 1;  // 1 forward, 0 backward
    void write(Writer& w) const { w.u32(channel).u32(forward); }
    static Args read(Reader& r) {
      Args a;
      a.channel = r.u32();
      a.forward = r.u32();
      return a;
    }
  };
  struct Returns {  // name size, name, rows, columns, data (rows x columns float32), direction (1 up)
    std::string channel_name;
    std::int32_t rows = 0, columns = 0;
    std::vector<float> data;
    std::uint32_t direction_up = 0;
    void write(Writer& w) const { w.string(channel_name).i32(rows).i32(columns).f32s(data).u32(direction_up); }
    static Returns read(Reader& r) {
      Returns x;
      x.channel_name = r.string();
      x.rows = r.i32();
      x.columns = r.i32();
      if (x.rows < 0 || x.columns < 0 || (x.columns > 0 && x.rows > kMaxBodySize / 4 / x.columns))
        throw ProtocolError("Scan.FrameDataGrab: " + std::to_string(x.rows) + " x " + std::to_string(x.columns) +
                            " is not a scan this body can hold");
      x.data = r.f32s(x.rows * x.columns);
      x.direction_up = r.u32();
      return x;
    }
  };
};

// ---- Oscilloscope High Resolution ----------------------------------------------
struct OsciHRChSet {
  static constexpr const char* name = "OsciHR.ChSet";
  using Args = I32;  // channel index 0-15
  using Returns = Empty;
};
struct OsciHROversamplSet {
  static constexpr const char* name = "OsciHR.OversamplSet";
  using Args = I32;  // 0-10: 1 MS/s divided by 2^index
  using Returns = Empty;
};
struct OsciHRSamplesSet {
  static constexpr const char* name = "OsciHR.SamplesSet";
  using Args = I32;
  using Returns = Empty;
};
struct OsciHRRun {
  static constexpr const char* name = "OsciHR.Run";
  using Args = Empty;
  using Returns = Empty;
};
struct OsciHROsciDataGet {
  static constexpr const char* name = "OsciHR.OsciDataGet";
  struct Args {
    std::uint16_t data_to_get = 0;  // 0 current, 1 next trigger
    double timeout_s = 1;
    void write(Writer& w) const { w.u16(data_to_get).f64(timeout_s); }
    static Args read(Reader& r) {
      Args a;
      a.data_to_get = r.u16();
      a.timeout_s = r.f64();
      return a;
    }
  };
  struct Returns {  // t0 size, t0, dt, Y size, Y, timeout
    std::string t0;
    double dt_s = 0;
    std::vector<float> y;
    std::uint32_t timed_out = 0;
    void write(Writer& w) const { w.string(t0).f64(dt_s).i32(static_cast<std::int32_t>(y.size())).f32s(y).u32(timed_out); }
    static Returns read(Reader& r) {
      Returns x;
      x.t0 = r.string();
      x.dt_s = r.f64();
      x.y = r.f32s(r.i32());
      x.timed_out = r.u32();
      return x;
    }
  };
};

}  // namespace telenano::nanonis::fn

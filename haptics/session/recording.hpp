// Session recordings (issue 6): an append-only binary file holding the
// teleoperation loop's log row of every tick plus the UI's events, written by
// the app while it runs and read back by `telenano replay` and the app's
// replay mode.
//
// Layout (all integers little-endian):
//   magic      8 bytes  "TNREC01\n"
//   header     u32 length, the header JSON (UTF-8), u32 CRC-32 of the JSON
//   records    u32 length L of the body, body (L bytes), u32 CRC-32 of
//              (the length field + body); the body is u8 type + payload:
//                type 1, sample: the header's "sample_columns" as f64 each
//                type 2, event:  f64 t_s, then a JSON object (UTF-8)
//                type 3, end:    u64 samples, u64 events (written on close)
//                type 4, particles (pushing sessions, issue 17): u32 count,
//                        then per particle the header's "particle_fields"
//                        as f64 each; it belongs to the sample before it
//                type 5, axes (3-DOF sessions, push-3d): the header's
//                        "axis_columns" as f64 each; it belongs to the
//                        sample before it (whose 1-DOF columns hold z)
// A file without "particle_fields" (every recording before issue 17) has
// no type-4 records and reads as before; one without "axis_columns" (every
// recording before the 3-DOF block) no type-5 records. A reader skips a
// record type it does not know, so older readers read newer files' samples.
// The writer only appends whole records and hands them to the kernel at
// least every 100 ms, so a killed app leaves a file whose last record may be
// torn, and without the end record. The reader keeps every good record: one
// that fails its checksum or is malformed is skipped, the reader
// resynchronises on the next record whose framing and CRC are right, and
// says what it lost (`lost`); a torn or missing end is reported in `tail`.
// It fails only on a file that is not a recording at all. Only a file with
// its end record and nothing lost is complete.
//
// The writer refuses a target that is a folder, a device or a FIFO, and a
// file another process is recording to (an exclusive lock while it writes).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/session/teleop_snapshot.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

// The sample columns, in file order, named with their units (the replay
// CSV's header). fault and contact are stored as exact small integers.
constexpr std::size_t kSampleColumnCount = 19;
const std::array<const char*, kSampleColumnCount>& sample_columns();

// One value of a TeleopRecord by column index (fault, contact as doubles).
double sample_value(const haptics::TeleopRecord& record, std::size_t column);

// CRC-32 (IEEE 802.3, reflected, as zlib and PNG use it) over `size` bytes,
// continuing from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

// One particle of a pushing session at a tick: on the sample, its turn
// (theta, about -e_l), its contact state, the tip's force on it in the
// sample plane.
enum class RecordedParticleState : std::uint8_t { free = 0, pushed = 1, sliding = 2, rolling = 3 };
struct RecordedParticle {
  double x_m = 0, y_m = 0, angle_rad = 0;
  RecordedParticleState state = RecordedParticleState::free;
  double F_x_N = 0, F_y_N = 0;
};
// The per-particle fields in file order (the replay CSV's p<i>_<field>).
constexpr std::size_t kParticleFieldCount = 6;
const std::array<const char*, kParticleFieldCount>& particle_fields();
double particle_value(const RecordedParticle& particle, std::size_t field);  // state as a double
inline constexpr std::uint32_t kMaxRecordedParticles = 1024;

// The particles after sample `sample_index` (the number of samples before them, less one).
struct ParticleFrame {
  std::size_t sample_index = 0;
  std::vector<RecordedParticle> particles;
};

// The 3-DOF master and slave of a tick (push-3d), axes x, y, z: what the
// 1-DOF sample columns cannot hold. The sample beside it carries z in its
// 1-DOF columns, the normal signal, the tip and the contacts.
struct RecordedAxes {
  std::array<double, 3> master_x_m{}, master_F_N{}, master_tau_N{}, slave_x_m{}, slave_F_N{};
  double lateral_V = 0, zeta_lateral_m = 0;  // the torsional channel
};
// The axis columns in file order (the push-3d CSV's names; the replay
// CSV's axes_<name>).
constexpr std::size_t kAxisColumnCount = 17;
constexpr std::size_t kAxisTripleColumns = 15;  // the first ones: five quantities times x, y, z
const std::array<const char*, kAxisColumnCount>& axis_columns();
double axis_value(const RecordedAxes& axes, std::size_t column);

// The axes after sample `sample_index`.
struct AxesFrame {
  std::size_t sample_index = 0;
  RecordedAxes axes;
};

struct RecordingEvent {
  double t_s = 0;      // loop time of the event [s]
  json::Value data;    // {"kind": "...", ...}
};

// Writes one recording. Not thread-safe: one thread owns it (the app's
// recorder thread). Records are buffered until flush(); the destructor
// flushes and closes.
class RecordingWriter {
 public:
  // Creates (truncates) `path` and writes the header; `meta` is merged into
  // it (mode, parameter set, controller...). telenano::FileError on failure.
  RecordingWriter(const std::string& path, const json::Value& meta);
  // Writes the end record and closes (close() errors are lost here).
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void add_sample(const haptics::TeleopRecord& record);
  // The particles at the last sample's tick (pushing sessions).
  void add_particles(const std::vector<RecordedParticle>& particles);
  // The 3-DOF axes at the last sample's tick (push-3d sessions).
  void add_axes(const RecordedAxes& axes);
  void add_event(double t_s, const json::Value& event);
  // Hand the buffered records to the kernel (one write per call).
  // telenano::FileError when the write fails.
  void flush();
  // The end record, flush, fsync and close; telenano::FileError when any
  // fails. Nothing may be added after it.
  void close();

  const std::string& path() const { return path_; }
  std::uint64_t samples() const { return samples_; }
  std::uint64_t events() const { return events_; }
  std::uint64_t bytes_written() const { return bytes_written_; }

 private:
  void append_record(std::uint8_t type, const std::string& body_without_type);
  std::string path_;
  bool closed_ = false;
  int fd_ = -1;
  std::string buffer_;
  std::uint64_t samples_ = 0, events_ = 0, bytes_written_ = 0;
  bool sampled_ = false;
};

struct Recording {
  json::Value header;
  std::vector<haptics::TeleopRecord> samples;
  std::vector<RecordingEvent> events;
  std::vector<ParticleFrame> particle_frames;  // pushing sessions; empty for tele-touch and older files
  std::vector<AxesFrame> axes_frames;          // 3-DOF sessions; empty for 1-DOF ones and older files
  std::uint64_t file_bytes = 0;
  std::uint64_t valid_bytes = 0;   // up to the end of the last good record
  std::string tail;                // "" when the file ends with its end record, else what is wrong with its end
  std::vector<std::string> lost;   // skipped stretches inside: "bytes A-B (N records?): why"
  std::uint64_t lost_bytes = 0;    // their total length
  bool ended = false;              // the end record was read
  bool complete() const { return ended && tail.empty() && lost.empty(); }
};

// The largest recording read (a day at 1 kHz is about 13 GB; 4 GiB is over
// seven hours) and header (a few kB of JSON: mode, parameter set).
inline constexpr std::uint64_t kMaxRecordingBytes = std::uint64_t(1) << 32;

// telenano::FileError (with the byte offset) when the file cannot be read or
// its magic or header is bad; damage inside is skipped and listed in `lost`,
// a torn or missing end reported in `tail`.
Recording read_recording(const std::string& path);
// The same from the file's bytes (`name` in the messages; the fuzz target's entry).
Recording read_recording_bytes(std::string_view bytes, const std::string& name);

// Whether `path` can take a recording (its folder exists, it is not a
// folder, device or FIFO): telenano::FileError saying why not. For
// refusing a bad --record before a session starts.
void check_recording_target(const std::string& path);

}  // namespace telenano::haptics

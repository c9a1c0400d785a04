#include "haptics/session/recording.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"
#include "physics/core/utc_time.hpp"

namespace telenano::haptics {

namespace {

constexpr char kMagic[8] = {'T', 'N', 'R', 'E', 'C', '0', '1', '\n'};
constexpr std::uint8_t kTypeSample = 1, kTypeEvent = 2, kTypeEnd = 3, kTypeParticles = 4, kTypeAxes = 5;
constexpr std::uint32_t kMaxHeaderBytes = 1u << 20;  // a header is a few kB; more is not a recording
constexpr std::uint32_t kMaxRecordBytes = 1u << 20;
constexpr std::uint32_t kMaxEventBytes = 1u << 16;   // an event is a small JSON object
constexpr std::uint32_t kEndBytes = 1 + 8 + 8;
// A header's JSON: the meta and the parameter set, a few hundred keys.
const json::Limits kHeaderLimits{32, 1u << 14, 1u << 16};

// ---- Little-endian byte packing ---------------------------------------------
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f64(std::string& out, double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
}
std::uint32_t get_u32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
std::uint64_t get_u64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | p[i];
  return v;
}
double get_f64(const unsigned char* p) {
  std::uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) bits = bits << 8 | p[i];
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// The field of a TeleopRecord for a column (kept beside sample_columns()).
void set_sample_value(haptics::TeleopRecord& r, std::size_t column, double v) {
  switch (column) {
    case 0: r.t_s = v; break;
    case 1: r.master_x_m = v; break;
    case 2: r.master_F_N = v; break;
    case 3: r.slave_x_m = v; break;
    case 4: r.slave_F_N = v; break;
    case 5: r.alpha_p_master_x_m = v; break;
    case 6: r.alpha_f_slave_F_N = v; break;
    case 7: r.master_tau_N = v; break;
    case 8: r.fault = v >= 0 && v <= 4294967295.0 ? static_cast<std::uint32_t>(v) : 0; break;  // bits; else none
    case 9: r.master_x_ref_m = v; break;
    case 10: r.gap_m = v; break;
    case 11: r.deflection_V = v; break;
    case 12: r.surface_height_m = v; break;
    case 13: r.tip_x_m = v; break;
    case 14: r.tip_y_m = v; break;
    case 15: r.stage_z_m = v; break;
    case 16: r.compute_s = v; break;
    case 17: r.contact = v != 0; break;
    case 18: r.link_delay_s = v; break;
    default: break;
  }
}

}  // namespace

const std::array<const char*, kSampleColumnCount>& sample_columns() {
  static const std::array<const char*, kSampleColumnCount> names = {
      "t_s",     "x_m_m",    "F_m_N",         "x_s_m",     "F_s_N",   "alpha_p_x_m_m", "alpha_f_F_s_N",
      "tau_m_N", "fault",    "x_mr_m",        "gap_m",     "deflection_V", "surface_height_m", "tip_x_m",
      "tip_y_m", "stage_z_m", "compute_s",    "contact",   "link_delay_s"};
  return names;
}

const std::array<const char*, kParticleFieldCount>& particle_fields() {
  static const std::array<const char*, kParticleFieldCount> names = {"x_m", "y_m", "angle_rad", "state", "F_x_N",
                                                                     "F_y_N"};
  return names;
}

double particle_value(const RecordedParticle& p, std::size_t field) {
  switch (field) {
    case 0: return p.x_m;
    case 1: return p.y_m;
    case 2: return p.angle_rad;
    case 3: return double(p.state);
    case 4: return p.F_x_N;
    case 5: return p.F_y_N;
    default: return 0.0;
  }
}

namespace {

void set_particle_value(RecordedParticle& p, std::size_t field, double v) {
  switch (field) {
    case 0: p.x_m = v; break;
    case 1: p.y_m = v; break;
    case 2: p.angle_rad = v; break;
    case 3: p.state = v >= 0 && v <= 3 ? RecordedParticleState(int(v)) : RecordedParticleState::free; break;
    case 4: p.F_x_N = v; break;
    case 5: p.F_y_N = v; break;
    default: break;
  }
}

}  // namespace

const std::array<const char*, kAxisColumnCount>& axis_columns() {
  static const std::array<const char*, kAxisColumnCount> names = {
      "x_m_m",     "y_m_m",     "z_m_m",     "F_m_x_N", "F_m_y_N", "F_m_z_N", "x_s_m",     "y_s_m",         "z_s_m",
      "F_s_x_N",   "F_s_y_N",   "F_s_z_N",   "tau_m_x_N", "tau_m_y_N", "tau_m_z_N", "lateral_V", "zeta_lateral_m"};
  return names;
}

namespace {

// The field of RecordedAxes behind an axis column (x, y, z per quantity).
double* axis_field(RecordedAxes& a, std::size_t column) {
  std::array<double, 3>* const per_axis[5] = {&a.master_x_m, &a.master_F_N, &a.slave_x_m, &a.slave_F_N,
                                              &a.master_tau_N};
  if (column < kAxisTripleColumns) return &(*per_axis[column / 3])[column % 3];
  if (column == kAxisTripleColumns) return &a.lateral_V;
  if (column == kAxisTripleColumns + 1) return &a.zeta_lateral_m;
  return nullptr;
}

}  // namespace

double axis_value(const RecordedAxes& axes, std::size_t column) {
  const double* v = axis_field(const_cast<RecordedAxes&>(axes), column);
  return v ? *v : 0.0;
}

double sample_value(const haptics::TeleopRecord& r, std::size_t column) {
  switch (column) {
    case 0: return r.t_s;
    case 1: return r.master_x_m;
    case 2: return r.master_F_N;
    case 3: return r.slave_x_m;
    case 4: return r.slave_F_N;
    case 5: return r.alpha_p_master_x_m;
    case 6: return r.alpha_f_slave_F_N;
    case 7: return r.master_tau_N;
    case 8: return double(r.fault);
    case 9: return r.master_x_ref_m;
    case 10: return r.gap_m;
    case 11: return r.deflection_V;
    case 12: return r.surface_height_m;
    case 13: return r.tip_x_m;
    case 14: return r.tip_y_m;
    case 15: return r.stage_z_m;
    case 16: return r.compute_s;
    case 17: return r.contact ? 1.0 : 0.0;
    case 18: return r.link_delay_s;
    default: return 0.0;
  }
}

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  // Table of the reflected polynomial 0xEDB88320, built once.
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

// ---- Writer --------------------------------------------------------------------

void check_recording_target(const std::string& path) {
  if (path.empty()) throw FileError("''", "no recording file name given");
  if (const std::string kind = core::special_file_kind(path); !kind.empty())
    throw FileError(path, "is " + kind + ", not a file a recording can be written to");
  std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) folder = ".";
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw FileError(path, "cannot create the recording: its folder " + folder.string() + " does not exist");
  // Permissions say little to root and nothing about /proc: try it. A file
  // made here is removed again; an existing one is opened, not truncated.
  const bool existed = ::stat(path.c_str(), &st) == 0;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY | (existed ? 0 : O_CREAT | O_EXCL), 0644);
  if (fd < 0) throw FileError(path, std::string("cannot create the recording: ") + std::strerror(errno));
  ::close(fd);
  if (!existed) ::unlink(path.c_str());
}

RecordingWriter::RecordingWriter(const std::string& path, const json::Value& meta) : path_(path) {
  check_recording_target(path);
  // No O_TRUNC yet: a file another app is recording to must stay whole.
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0644);
  if (fd_ < 0) throw FileError(path, std::string("cannot create the recording: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw FileError(path, "is not a regular file; a recording needs one");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw FileError(path, "is being recorded to by another process");
  }
  if (::ftruncate(fd_, 0) != 0) {
    const int err = errno;
    ::close(fd_);
    throw FileError(path, std::string("cannot create the recording: ") + std::strerror(err));
  }
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  json::Value header;
  header["format"] = "telenano-recording";
  header["version"] = 1;
  header["created_utc"] = core::utc_now();
  json::Array columns;
  for (const char* c : sample_columns()) columns.emplace_back(c);
  header["sample_columns"] = std::move(columns);
  json::Array fields;
  for (const char* f : particle_fields()) fields.emplace_back(f);
  header["particle_fields"] = std::move(fields);
  json::Array axes;
  for (const char* a : axis_columns()) axes.emplace_back(a);
  header["axis_columns"] = std::move(axes);
  if (meta.is_object())
    for (const auto& [key, value] : meta.as_object()) header[key] = value;
  const std::string text = header.dump();
  buffer_.append(kMagic, sizeof kMagic);
  put_u32(buffer_, static_cast<std::uint32_t>(text.size()));
  buffer_ += text;
  put_u32(buffer_, crc32(text.data(), text.size()));
  flush();
}

RecordingWriter::~RecordingWriter() {
  try {
    close();
  } catch (const FileError&) {
    // A destructor cannot report it; the file ends at the last good record.
  }
  if (fd_ >= 0) ::close(fd_);
}

void RecordingWriter::close() {
  if (closed_) return;
  closed_ = true;
  std::string end;
  put_u64(end, samples_);
  put_u64(end, events_);
  append_record(kTypeEnd, end);
  flush();
  const int fd = fd_;
  fd_ = -1;
  const bool synced = ::fsync(fd) == 0;
  const int err = errno;
  if (::close(fd) != 0 || !synced)
    throw FileError(path_, std::string("recording write failed: ") + std::strerror(synced ? errno : err));
}

void RecordingWriter::append_record(std::uint8_t type, const std::string& payload) {
  const std::uint32_t length = static_cast<std::uint32_t>(payload.size() + 1);
  const std::size_t start = buffer_.size();
  put_u32(buffer_, length);
  buffer_.push_back(static_cast<char>(type));
  buffer_ += payload;
  put_u32(buffer_, crc32(buffer_.data() + start, buffer_.size() - start));
}

void RecordingWriter::add_sample(const haptics::TeleopRecord& record) {
  if (closed_) return;
  std::string payload;
  payload.reserve(8 * kSampleColumnCount);
  for (std::size_t c = 0; c < kSampleColumnCount; ++c) put_f64(payload, sample_value(record, c));
  append_record(kTypeSample, payload);
  ++samples_;
  sampled_ = true;
}

void RecordingWriter::add_particles(const std::vector<RecordedParticle>& particles) {
  if (closed_ || !sampled_ || particles.size() > kMaxRecordedParticles) return;
  std::string payload;
  payload.reserve(4 + 8 * kParticleFieldCount * particles.size());
  put_u32(payload, static_cast<std::uint32_t>(particles.size()));
  for (const RecordedParticle& p : particles)
    for (std::size_t f = 0; f < kParticleFieldCount; ++f) put_f64(payload, particle_value(p, f));
  append_record(kTypeParticles, payload);
}

void RecordingWriter::add_axes(const RecordedAxes& axes) {
  if (closed_ || !sampled_) return;
  std::string payload;
  payload.reserve(8 * kAxisColumnCount);
  for (std::size_t c = 0; c < kAxisColumnCount; ++c) put_f64(payload, axis_value(axes, c));
  append_record(kTypeAxes, payload);
}

void RecordingWriter::add_event(double t_s, const json::Value& event) {
  if (closed_) return;
  std::string payload;
  put_f64(payload, t_s);
  payload += event.dump();
  append_record(kTypeEvent, payload);
  ++events_;
}

void RecordingWriter::flush() {
  if (fd_ < 0) return;
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      buffer_.erase(0, done);
      bytes_written_ += done;
      throw FileError(path_, std::string("recording write failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  bytes_written_ += done;
  buffer_.clear();
}

// ---- Reader ----------------------------------------------------------------------

namespace {

// Whether a whole record with a good checksum starts at `at`.
bool framed_at(const unsigned char* data, std::size_t size, std::size_t at) {
  if (size - at < 4 + 1 + 4) return false;
  const std::uint32_t length = get_u32(data + at);
  if (length < 1 || length > kMaxRecordBytes || size - at - 4 - 4 < length) return false;
  return crc32(data + at, 4 + length) == get_u32(data + at + 4 + length);
}

// The same, and of a type this reader knows with the size it has: what a
// resynchronising scan looks for (the strict sizes leave few candidates
// whose checksum must be computed).
bool record_at(const unsigned char* data, std::size_t size, std::size_t at, std::size_t sample_bytes,
               std::size_t particle_bytes, std::size_t axes_bytes) {
  if (size - at < 4 + 1 + 4) return false;
  const std::uint32_t length = get_u32(data + at);
  const std::uint8_t type = data[at + 4];
  const bool size_ok = (type == kTypeSample && length == 1 + sample_bytes) ||
                       (type == kTypeEvent && length >= 9 && length <= kMaxEventBytes) ||
                       (type == kTypeEnd && length == kEndBytes) ||
                       (type == kTypeParticles && particle_bytes > 0 && length >= 5 &&
                        (length - 5) % particle_bytes == 0 && (length - 5) / particle_bytes <= kMaxRecordedParticles) ||
                       (type == kTypeAxes && axes_bytes > 0 && length == 1 + axes_bytes);
  return size_ok && framed_at(data, size, at);
}

// Why the record at `at` is not one (for the report).
std::string record_problem(const unsigned char* data, std::size_t size, std::size_t at) {
  if (size - at < 4 + 1 + 4) return "cut short (" + std::to_string(size - at) + " bytes left)";
  const std::uint32_t length = get_u32(data + at);
  if (length < 1 || length > kMaxRecordBytes) return "has an implausible length " + std::to_string(length);
  if (size - at - 4 - 4 < length)
    return "cut short (" + std::to_string(length) + " bytes announced, " + std::to_string(size - at - 4) + " left)";
  return "fails its checksum";
}

// The names a header lists under `key`, as indices into `ours` (-1: a name
// this reader does not know, skipped so that newer files still read); empty
// when the header has no such list.
template <std::size_t N>
std::vector<int> header_map(const json::Value& header, const char* key, const std::array<const char*, N>& ours) {
  std::vector<int> map;
  if (const json::Value* names = header.find(key); names && names->is_array())
    for (const json::Value& c : names->as_array()) {
      int index = -1;
      if (c.is_string())
        for (std::size_t k = 0; k < N; ++k)
          if (c.as_string() == ours[k]) index = int(k);
      map.push_back(index);
    }
  return map;
}

}  // namespace

Recording read_recording(const std::string& path) {
  return read_recording_bytes(core::read_input_text(path, kMaxRecordingBytes, "recording"), path);
}

Recording read_recording_bytes(std::string_view bytes, const std::string& path) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t size = bytes.size();
  Recording rec;
  rec.file_bytes = size;

  // Magic and header: without them this is not a recording.
  if (size < sizeof kMagic || std::memcmp(data, kMagic, sizeof kMagic) != 0)
    throw FileError(path, 0, "not a telenano recording (magic \"TNREC01\" missing)");
  std::size_t at = sizeof kMagic;
  if (size < at + 4) throw FileError(path, at, "header length cut short");
  const std::uint32_t header_length = get_u32(data + at);
  if (header_length > kMaxHeaderBytes || size < at + 4 + header_length + 4)
    throw FileError(path, at, "header of " + std::to_string(header_length) + " bytes is cut short or implausible");
  const std::string header_text(bytes.data() + at + 4, header_length);
  if (crc32(header_text.data(), header_text.size()) != get_u32(data + at + 4 + header_length))
    throw FileError(path, at, "header checksum mismatch");
  try {
    rec.header = json::parse(header_text, "header", kHeaderLimits);
  } catch (const InputError& e) {
    throw FileError(path, at + 4, e.what());
  }
  const json::Value* columns = rec.header.find("sample_columns");
  if (!columns || !columns->is_array() || columns->as_array().empty())
    throw FileError(path, at + 4, "header has no sample_columns");
  // Map the file's columns onto ours (unknown ones are skipped, so newer
  // files with more columns still read); the particle fields (absent before
  // issue 17) and the axis columns (absent before the 3-DOF block) likewise.
  const std::vector<int> column_map = header_map(rec.header, "sample_columns", sample_columns());
  const std::vector<int> field_map = header_map(rec.header, "particle_fields", particle_fields());
  const std::vector<int> axes_map = header_map(rec.header, "axis_columns", axis_columns());
  const std::size_t sample_bytes = 8 * column_map.size();
  const std::size_t particle_bytes = 8 * field_map.size();
  const std::size_t axes_bytes = 8 * axes_map.size();
  at += 4 + header_length + 4;
  rec.valid_bytes = at;

  // Records: every good one is kept; a bad one is skipped up to the next
  // good record, and the stretch is reported.
  constexpr std::size_t kMaxLostReported = 20;
  auto lose = [&](std::size_t from, std::size_t to, const std::string& why) {
    rec.lost_bytes += to - from;
    if (rec.lost.size() < kMaxLostReported)
      rec.lost.push_back("bytes " + std::to_string(from) + "-" + std::to_string(to) + ": " + why);
    else if (rec.lost.size() == kMaxLostReported)
      rec.lost.push_back("(more damage not listed)");
  };
  while (at < size) {
    if (rec.ended) {  // bytes after the end record: not from the writer that closed it
      lose(at, size, "follow the end record");
      break;
    }
    if (!framed_at(data, size, at)) {
      const std::string why = "record at byte " + std::to_string(at) + " " + record_problem(data, size, at);
      std::size_t next = at + 1;
      while (next < size && !record_at(data, size, next, sample_bytes, particle_bytes, axes_bytes)) ++next;
      if (next >= size) {  // nothing good after it: the torn end of a killed session
        rec.tail = why;
        break;
      }
      lose(at, next, why);
      at = next;
      continue;
    }
    const std::uint32_t length = get_u32(data + at);
    const std::uint8_t type = data[at + 4];
    const unsigned char* payload = data + at + 5;
    const std::size_t payload_size = length - 1;
    if (type == kTypeSample && payload_size != sample_bytes) {
      lose(at, at + 4 + length + 4,
           "sample at byte " + std::to_string(at) + " has " + std::to_string(payload_size) + " bytes, expected " +
               std::to_string(sample_bytes));
    } else if (type == kTypeSample) {
      haptics::TeleopRecord r{};
      for (std::size_t c = 0; c < column_map.size(); ++c)
        if (column_map[c] >= 0) set_sample_value(r, std::size_t(column_map[c]), get_f64(payload + 8 * c));
      rec.samples.push_back(r);
    } else if (type == kTypeEvent && payload_size >= 8) {
      RecordingEvent e;
      e.t_s = get_f64(payload);
      try {
        e.data = json::parse(std::string_view(reinterpret_cast<const char*>(payload + 8), payload_size - 8), "event");
        rec.events.push_back(std::move(e));
      } catch (const InputError&) {  // CRC right, content wrong: that record only
        lose(at, at + 4 + length + 4, "event at byte " + std::to_string(at) + " is not JSON");
      }
    } else if (type == kTypeParticles) {
      const std::uint32_t count = payload_size >= 4 ? get_u32(payload) : 0;
      if (particle_bytes == 0 || payload_size < 4 || count > kMaxRecordedParticles ||
          payload_size != 4 + std::size_t(count) * particle_bytes || rec.samples.empty()) {
        lose(at, at + 4 + length + 4, "particle record at byte " + std::to_string(at) + " does not match the header");
      } else {
        ParticleFrame frame;
        frame.sample_index = rec.samples.size() - 1;
        frame.particles.resize(count);
        for (std::uint32_t i = 0; i < count; ++i)
          for (std::size_t f = 0; f < field_map.size(); ++f)
            if (field_map[f] >= 0)
              set_particle_value(frame.particles[i], std::size_t(field_map[f]),
                                 get_f64(payload + 4 + i * particle_bytes + 8 * f));
        rec.particle_frames.push_back(std::move(frame));
      }
    } else if (type == kTypeAxes) {
      if (axes_bytes == 0 || payload_size != axes_bytes || rec.samples.empty()) {
        lose(at, at + 4 + length + 4, "axes record at byte " + std::to_string(at) + " does not match the header");
      } else {
        AxesFrame frame;
        frame.sample_index = rec.samples.size() - 1;
        for (std::size_t c = 0; c < axes_map.size(); ++c)
          if (axes_map[c] >= 0) *axis_field(frame.axes, std::size_t(axes_map[c])) = get_f64(payload + 8 * c);
        rec.axes_frames.push_back(frame);
      }
    } else if (type == kTypeEnd && payload_size == kEndBytes - 1) {
      rec.ended = true;
      if (get_u64(payload) != rec.samples.size() || get_u64(payload + 8) != rec.events.size())
        rec.tail = "the end record counts " + std::to_string(get_u64(payload)) + " samples and " +
                   std::to_string(get_u64(payload + 8)) + " events, the file holds " +
                   std::to_string(rec.samples.size()) + " and " + std::to_string(rec.events.size());
    }
    at += 4 + length + 4;
    rec.valid_bytes = at;
  }
  if (!rec.ended && rec.tail.empty())
    rec.tail = "no end record: the recording was not closed (the app was killed?)";
  else if (!rec.ended)
    rec.tail += "; no end record: the recording was not closed (the app was killed?)";
  return rec;
}

}  // namespace telenano::haptics

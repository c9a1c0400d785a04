// libFuzzer target: the session-recording reader (.tnrec; haptics/session/
// recording.hpp), with its particle and 3-DOF axes blocks. It may refuse a
// file only with FileError (not a recording: magic, header); damage inside is
// skipped and reported. Whatever it accepted is written again with the
// writer (samples, each followed by its particle and axes frames, then the
// events) and read back: the same values, complete, nothing lost.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "haptics/session/recording.hpp"
#include "tests/fuzz/fuzz_common.hpp"

namespace {

using namespace telenano;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const std::string& scratch() {
  static const std::string path = [] {
    const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    return (dir / ("telenano-fuzz-tnrec-" + std::to_string(::getpid()) + ".tnrec")).string();
  }();
  return path;
}

void rewrite(const haptics::Recording& rec) {
  json::Value meta = json::Object{};
  for (const auto& [key, value] : rec.header.as_object())
    if (key != "format" && key != "version" && key != "created_utc" && key != "sample_columns" &&
        key != "particle_fields" && key != "axis_columns")
      meta[key] = value;
  {
    haptics::RecordingWriter w(scratch(), meta);
    std::size_t p = 0, a = 0;
    for (std::size_t k = 0; k < rec.samples.size(); ++k) {
      w.add_sample(rec.samples[k]);
      for (; p < rec.particle_frames.size() && rec.particle_frames[p].sample_index == k; ++p)
        w.add_particles(rec.particle_frames[p].particles);
      for (; a < rec.axes_frames.size() && rec.axes_frames[a].sample_index == k; ++a) w.add_axes(rec.axes_frames[a].axes);
    }
    if (p != rec.particle_frames.size() || a != rec.axes_frames.size()) fuzz::finding("frames out of sample order");
    for (const auto& e : rec.events) w.add_event(e.t_s, e.data);
    w.close();
  }
  const haptics::Recording again = haptics::read_recording(scratch());
  if (!again.complete()) fuzz::finding("the rewritten recording is not complete");
  if (again.samples.size() != rec.samples.size() || again.events.size() != rec.events.size() ||
      again.particle_frames.size() != rec.particle_frames.size() || again.axes_frames.size() != rec.axes_frames.size())
    fuzz::finding("the rewrite changed a count");
  for (std::size_t k = 0; k < rec.samples.size(); ++k)
    for (std::size_t c = 0; c < haptics::kSampleColumnCount; ++c)
      if (!same_bits(haptics::sample_value(rec.samples[k], c), haptics::sample_value(again.samples[k], c)))
        fuzz::finding("the rewrite changed a sample");
  for (std::size_t f = 0; f < rec.particle_frames.size(); ++f) {
    const auto &x = rec.particle_frames[f], &y = again.particle_frames[f];
    if (x.sample_index != y.sample_index || x.particles.size() != y.particles.size())
      fuzz::finding("the rewrite moved a particle frame");
    for (std::size_t i = 0; i < x.particles.size(); ++i)
      for (std::size_t c = 0; c < haptics::kParticleFieldCount; ++c)
        if (!same_bits(haptics::particle_value(x.particles[i], c), haptics::particle_value(y.particles[i], c)))
          fuzz::finding("the rewrite changed a particle");
  }
  for (std::size_t f = 0; f < rec.axes_frames.size(); ++f) {
    if (rec.axes_frames[f].sample_index != again.axes_frames[f].sample_index) fuzz::finding("the rewrite moved axes");
    for (std::size_t c = 0; c < haptics::kAxisColumnCount; ++c)
      if (!same_bits(haptics::axis_value(rec.axes_frames[f].axes, c), haptics::axis_value(again.axes_frames[f].axes, c)))
        fuzz::finding("the rewrite changed an axis value");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto read = fuzz::accepted([&] {
    return haptics::read_recording_bytes(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.tnrec");
  });
  if (!read) return 0;
  if (read->valid_bytes > read->file_bytes || read->lost_bytes > read->file_bytes) fuzz::finding("byte counts beyond the file");
  if (!read->header.is_object()) fuzz::finding("accepted a header that is not an object");
  rewrite(*read);
  return 0;
}

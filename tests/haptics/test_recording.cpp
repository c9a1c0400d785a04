// Session recordings: the file format round-trips every signal bit for bit,
// a torn or corrupt tail is detected and left out, `telenano replay`
// reproduces the recorded signals exactly, and the live recorder hands rows
// to the kernel within its flush period (what a kill would lose).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "haptics/session/live_session.hpp"
#include "haptics/session/recording.hpp"
#include "haptics/session/teleop_session.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
using haptics::TeleopRecord;

namespace {

physics::Params si() { return physics::load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-6.7.1.json"); }

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("telenano-test-recording-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// 1.5 s of the touch-si set on the simulated clock: the cursor presses at
// 0.2 s so that the tip reaches the sample (contact, forces, faults vary).
std::vector<TeleopRecord> simulated_rows() {
  haptics::SessionConfig c;
  c.slave.initial_gap_m = 0.1e-6;
  haptics::TeleopSession session(si(), c);
  auto queue = std::make_unique<haptics::RecordQueue>();
  session.set_record_queue(queue.get());
  std::vector<TeleopRecord> rows;
  auto drain = [&] {
    for (TeleopRecord r; queue->pop(r);) rows.push_back(r);
  };
  session.run_simulated(200);
  drain();
  session.send({haptics::LoopCommand::Kind::SetCursor, 2e-3});
  for (int i = 0; i < 13; ++i) {
    session.run_simulated(100);
    drain();
  }
  return rows;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_rows_equal(const std::vector<TeleopRecord>& expected, const std::vector<TeleopRecord>& got) {
  ASSERT_EQ(expected.size(), got.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (std::size_t c = 0; c < haptics::kSampleColumnCount; ++c)
      ASSERT_TRUE(same_bits(haptics::sample_value(expected[i], c), haptics::sample_value(got[i], c)))
          << "row " << i << " column " << haptics::sample_columns()[c];
}

std::string write_recording(const std::string& name, const std::vector<TeleopRecord>& rows) {
  const std::string path = temp_path(name);
  json::Value meta;
  meta["mode"] = "tele-touch";
  meta["rate_hz"] = 1000;
  haptics::RecordingWriter w(path, meta);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    w.add_sample(rows[i]);
    if (i == 200) {
      json::Value e;
      e["kind"] = "set_cursor";
      e["a"] = 2e-3;
      w.add_event(rows[i].t_s, e);
    }
  }
  return path;
}

std::uintmax_t file_size(const std::string& p) { return std::filesystem::file_size(p); }

}  // namespace

TEST(Recording, Crc32MatchesTheStandardCheckValue) {
  // The CRC-32 check value of "123456789" (IEEE 802.3, as in zlib).
  EXPECT_EQ(haptics::crc32("123456789", 9), 0xCBF43926u);
}

TEST(Recording, RoundTripsEverySignalExactly) {
  const auto rows = simulated_rows();
  ASSERT_EQ(rows.size(), 1500u);
  bool any_contact = false;
  for (const auto& r : rows) any_contact |= r.contact;
  EXPECT_TRUE(any_contact) << "the press should reach the sample (the test covers the contact column)";
  const std::string path = write_recording("roundtrip.tnrec", rows);
  const haptics::Recording rec = haptics::read_recording(path);
  EXPECT_EQ(rec.tail, "");
  EXPECT_EQ(rec.valid_bytes, rec.file_bytes);
  EXPECT_EQ(rec.header.find("mode")->as_string(), "tele-touch");
  EXPECT_EQ(rec.header.find("format")->as_string(), "telenano-recording");
  expect_rows_equal(rows, rec.samples);
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_EQ(rec.events[0].t_s, rows[200].t_s);
  EXPECT_EQ(rec.events[0].data.find("kind")->as_string(), "set_cursor");
}

// The end record the writer adds on close: 4 + 1 + 16 + 4 bytes.
constexpr std::uintmax_t kEndRecordBytes = 25;
constexpr std::uintmax_t kSampleRecordBytes = 4 + 1 + haptics::kSampleColumnCount * 8 + 4;

// A kill leaves a record cut anywhere and no end record: every complete
// record before it is kept, and the reader says what it left out.
TEST(Recording, TornTailIsDetectedAndLeftOut) {
  const auto all = simulated_rows();
  const std::vector<TeleopRecord> rows(all.begin(), all.begin() + 300);
  const std::string path = write_recording("torn.tnrec", rows);
  const auto full = file_size(path);
  // The file ends with the end record; cut it off and 1, 77 and 152 bytes of
  // the last sample record.
  for (std::uintmax_t cut : {1u, 77u, 152u}) {
    const std::string torn = temp_path("torn-cut.tnrec");
    std::filesystem::copy_file(path, torn, std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(torn, full - kEndRecordBytes - cut);
    const haptics::Recording rec = haptics::read_recording(torn);
    EXPECT_EQ(rec.samples.size(), rows.size() - 1) << "cut " << cut;
    EXPECT_NE(rec.tail.find("cut short"), std::string::npos) << rec.tail;
    EXPECT_NE(rec.tail.find("no end record"), std::string::npos) << rec.tail;
    EXPECT_FALSE(rec.complete());
    EXPECT_EQ(rec.valid_bytes, full - kEndRecordBytes - kSampleRecordBytes);
    expect_rows_equal(std::vector<TeleopRecord>(rows.begin(), rows.end() - 1), rec.samples);
  }
}

// One flipped byte 31 % into a session lost the 69 % after it: now only the
// record it sits in is lost, the reader finds the next one by its framing
// and checksum and says what it skipped.
TEST(Recording, AFlippedByteLosesOnlyItsRecord) {
  const auto all = simulated_rows();
  const std::vector<TeleopRecord> rows(all.begin(), all.begin() + 1000);
  const std::string path = write_recording("flipped.tnrec", rows);
  const auto size = file_size(path);
  for (const std::uintmax_t at : {std::uintmax_t(0.31 * double(size)), size - kEndRecordBytes - 100 * kSampleRecordBytes - 2}) {
    const std::string copy = temp_path("flipped-copy.tnrec");
    std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
    {
      std::fstream f(copy, std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(static_cast<std::streamoff>(at));
      char c;
      f.read(&c, 1);
      c ^= 0x10;
      f.seekp(static_cast<std::streamoff>(at));
      f.write(&c, 1);
    }
    const haptics::Recording rec = haptics::read_recording(copy);
    EXPECT_EQ(rec.samples.size(), rows.size() - 1) << "flip at " << at;
    ASSERT_EQ(rec.lost.size(), 1u);
    EXPECT_NE(rec.lost[0].find("checksum"), std::string::npos) << rec.lost[0];
    EXPECT_EQ(rec.lost_bytes, kSampleRecordBytes);
    EXPECT_FALSE(rec.complete());
    // The rows after the damage are the recorded ones, bit for bit.
    EXPECT_TRUE(same_bits(rec.samples.back().t_s, rows.back().t_s));
  }
}

// The framing of a record itself damaged (its length field): the scan
// resynchronises on the next good record.
TEST(Recording, ADamagedLengthFieldIsSkippedToo) {
  const auto all = simulated_rows();
  const std::vector<TeleopRecord> rows(all.begin(), all.begin() + 100);
  const std::string path = write_recording("length.tnrec", rows);
  const auto size = file_size(path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - kEndRecordBytes - 50 * kSampleRecordBytes + 1));
    f.write("\xff", 1);  // the length's second byte: a length of ~65 kB
  }
  const haptics::Recording rec = haptics::read_recording(path);
  EXPECT_EQ(rec.samples.size(), rows.size() - 1);
  EXPECT_EQ(rec.lost.size(), 1u);
  EXPECT_TRUE(rec.ended);
}

// A session killed with SIGKILL never wrote its end record: it is not complete.
TEST(Recording, AFileWithoutItsEndRecordIsNotComplete) {
  const auto all = simulated_rows();
  const std::string path = temp_path("killed.tnrec");
  const std::string copy = temp_path("killed-copy.tnrec");
  {
    haptics::RecordingWriter w(path, json::Value(json::Object{}));
    for (std::size_t i = 0; i < 50; ++i) w.add_sample(all[i]);
    w.flush();
    std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);  // what a kill leaves
  }
  const haptics::Recording killed = haptics::read_recording(copy);
  EXPECT_EQ(killed.samples.size(), 50u);
  EXPECT_FALSE(killed.ended);
  EXPECT_FALSE(killed.complete());
  EXPECT_NE(killed.tail.find("no end record"), std::string::npos) << killed.tail;
  const auto replay = test_cli::run({"replay", copy});
  EXPECT_EQ(replay.status, 0) << replay.err;
  EXPECT_FALSE(json::parse(replay.out).find("complete")->as_bool());
  const haptics::Recording closed = haptics::read_recording(path);
  EXPECT_TRUE(closed.complete()) << closed.tail;
}

// The writer refuses what cannot take a recording, before the session.
TEST(Recording, TheWriterRefusesFoldersDevicesAndALockedFile) {
  const json::Value meta(json::Object{});
  EXPECT_THROW(haptics::RecordingWriter("/proc/x.tnrec", meta), FileError);
  EXPECT_THROW(haptics::RecordingWriter(std::filesystem::temp_directory_path().string(), meta), FileError);
  EXPECT_THROW(haptics::RecordingWriter("/dev/null", meta), FileError);
  EXPECT_THROW(haptics::check_recording_target("/no/such/folder/x.tnrec"), FileError);
  const std::string path = temp_path("locked.tnrec");
  haptics::RecordingWriter first(path, meta);
  try {
    haptics::RecordingWriter second(path, meta);
    ADD_FAILURE() << "two writers on one recording";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("another process"), std::string::npos) << e.what();
  }
  // gui --record: refused before any window opens (no display needed).
  for (const std::string& target : {std::string("/proc/x.tnrec"), std::filesystem::temp_directory_path().string()}) {
    const auto r = test_cli::run({"gui", "--record", target});
    test_cli::expect_one_line_refusal(r, "gui --record " + target, target);
  }
}

// A header of 100 000 keys took 26 s to be refused; 60 000 (within the
// 1 MiB a header may take) are refused at once by its cap on keys.
TEST(Recording, AHeaderWithTooManyKeysIsRefused) {
  std::string header = "{\"sample_columns\": [\"t_s\"]";
  for (int k = 0; k < 60000; ++k) header += ",\"k" + std::to_string(k) + "\": 0";
  header += "}";
  std::string file = "TNREC01\n";
  const auto put_u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) file.push_back(char(v >> (8 * i)));
  };
  put_u32(std::uint32_t(header.size()));
  file += header;
  put_u32(haptics::crc32(header.data(), header.size()));
  const std::string path = temp_path("keys.tnrec");
  std::ofstream(path, std::ios::binary) << file;
  try {
    haptics::read_recording(path);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("keys"), std::string::npos) << e.what();
  }
}

TEST(Recording, NotARecordingIsAFileError) {
  const std::string path = temp_path("not.tnrec");
  std::ofstream(path) << "t_s,F_N\n0,1\n";
  EXPECT_THROW(haptics::read_recording(path), FileError);
  EXPECT_THROW(haptics::read_recording(temp_path("missing.tnrec")), FileError);
}

// `telenano replay -o` writes the recorded signals exactly (shortest
// round-trip decimal text).
TEST(Recording, ReplayCliReproducesTheSignalsExactly) {
  const auto rows = simulated_rows();
  const std::string path = write_recording("cli.tnrec", rows);
  const std::string csv = temp_path("cli.csv");
  const auto result = test_cli::run({"replay", path, "-o", csv});
  ASSERT_EQ(result.status, 0) << result.err;
  const json::Value summary = json::parse(result.out);
  EXPECT_EQ(summary.find("samples")->as_number(), double(rows.size()));
  EXPECT_EQ(summary.find("complete")->as_bool(), true);
  EXPECT_GE(summary.find("contact_events")->as_number(), 1);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t_s,x_m_m,F_m_N,x_s_m,F_s_N,alpha_p_x_m_m,alpha_f_F_s_N,tau_m_N,fault,", 0), 0u) << line;
  std::size_t i = 0;
  for (; std::getline(in, line); ++i) {
    ASSERT_LT(i, rows.size());
    std::stringstream cells(line);
    std::string cell;
    for (std::size_t c = 0; std::getline(cells, cell, ','); ++c)
      ASSERT_TRUE(same_bits(std::stod(cell), haptics::sample_value(rows[i], c)))
          << "row " << i << " column " << haptics::sample_columns()[c] << ": " << cell;
  }
  EXPECT_EQ(i, rows.size());
}

TEST(Recording, ReplayCliRejectsAnotherFile) {
  const std::string path = temp_path("bad.tnrec");
  std::ofstream(path) << "hello";
  const auto result = test_cli::run({"replay", path});
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.err.find("not a telenano recording"), std::string::npos) << result.err;
}

// The live recorder: the loop's rows reach the file within the flush period
// (50 ms; a kill loses at most that). The file is read while it is still
// being written, as after a kill. The 150 ms wait leaves the link thread
// 100 ms of slack on this shared 2-core machine.
TEST(Recording, LiveRecorderFlushesWithinItsPeriod) {
  haptics::SessionConfig c;
  c.slave.initial_gap_m = 2e-6;
  c.loop.request_fifo = false;
  haptics::LiveSession live(si(), c);
  const std::string path = temp_path("live.tnrec");
  live.start_recording(path, json::Value(json::Object{}));
  live.post({haptics::LoopCommand::Kind::SetCursor, 1e-3});
  // (A recording asked for at start-up holds the rows from before the call:
  // LiveRecorderFromTheFirstRow.)
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::uint64_t recorded_by_now = live.recorded_samples();
  EXPECT_GT(recorded_by_now, 50u);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const haptics::Recording rec = haptics::read_recording(path);
  EXPECT_GE(rec.samples.size(), recorded_by_now);
  ASSERT_FALSE(rec.samples.empty());
  // The cursor command was forwarded to the loop and recorded as an event.
  ASSERT_FALSE(rec.events.empty());
  EXPECT_EQ(rec.events[0].data.find("kind")->as_string(), "set_cursor");
  // The same rows reached the UI's history (which also holds the rows from
  // before the recording started).
  std::uint64_t next = 0;
  std::vector<TeleopRecord> history;
  live.copy_since(next, history);
  std::size_t first = 0;
  while (first < history.size() && history[first].t_s != rec.samples.front().t_s) ++first;
  ASSERT_GE(history.size(), first + rec.samples.size());
  expect_rows_equal(std::vector<TeleopRecord>(history.begin() + long(first), history.begin() + long(first + rec.samples.size())),
                    rec.samples);
}

// `gui --record` starts the recorder after the views are built (0.8 s of
// rows lost: 3130 of 3961): with from_first_row the rows logged before the
// call go in first, so the file starts at the session's first tick.
TEST(Recording, LiveRecorderFromTheFirstRow) {
  haptics::SessionConfig c;
  c.slave.initial_gap_m = 2e-6;
  c.loop.request_fifo = false;
  haptics::LiveSession live(si(), c);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // the app building its views
  ASSERT_GT(live.rows_received(), 20u);
  const std::string path = temp_path("first-row.tnrec");
  live.start_recording(path, json::Value(json::Object{}), true);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  live.stop_recording();
  const haptics::Recording rec = haptics::read_recording(path);
  EXPECT_TRUE(rec.complete()) << rec.tail;
  std::uint64_t next = 0;
  std::vector<TeleopRecord> history;
  live.copy_since(next, history);
  ASSERT_FALSE(rec.samples.empty());
  EXPECT_TRUE(same_bits(rec.samples.front().t_s, history.front().t_s)) << "the recording misses the first rows";
  // No row twice and none missing where the copy meets the live rows.
  for (std::size_t i = 1; i < rec.samples.size(); ++i)
    ASSERT_TRUE(same_bits(rec.samples[i].t_s, history[i].t_s)) << "row " << i;
}

// Pushing sessions (issue 17): the particles' states round-trip bit for bit,
// each frame attached to the sample it follows.
TEST(Recording, ParticleFramesRoundTripExactly) {
  const std::string path = temp_path("particles.tnrec");
  std::vector<std::vector<haptics::RecordedParticle>> frames;
  {
    json::Value meta;
    meta["mode"] = "assemble";
    haptics::RecordingWriter w(path, meta);
    for (int k = 0; k < 5; ++k) {
      TeleopRecord r{};
      r.t_s = 1e-3 * k + 1.0 / 3.0;
      w.add_sample(r);
      std::vector<haptics::RecordedParticle> ps(std::size_t(k % 3 + 1));
      for (std::size_t i = 0; i < ps.size(); ++i) {
        ps[i].x_m = 1e-6 * double(i) + 1e-9 / 7.0 * k;
        ps[i].y_m = -2e-6 / 3.0 * double(k);
        ps[i].angle_rad = 0.1 * k - 0.05 * double(i);
        ps[i].state = haptics::RecordedParticleState(int((k + i) % 4));
        ps[i].F_x_N = 1e-8 / 3.0, ps[i].F_y_N = -4e-9 * k;
      }
      if (k != 2) {  // a tick without a particle record
        w.add_particles(ps);
        frames.push_back(ps);
      }
    }
    w.close();
  }
  const haptics::Recording rec = haptics::read_recording(path);
  EXPECT_TRUE(rec.complete());
  ASSERT_EQ(rec.samples.size(), 5u);
  ASSERT_EQ(rec.particle_frames.size(), 4u);
  const std::size_t expected_index[] = {0, 1, 3, 4};
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const haptics::ParticleFrame& got = rec.particle_frames[f];
    EXPECT_EQ(got.sample_index, expected_index[f]);
    ASSERT_EQ(got.particles.size(), frames[f].size());
    for (std::size_t i = 0; i < got.particles.size(); ++i)
      for (std::size_t c = 0; c < haptics::kParticleFieldCount; ++c)
        EXPECT_TRUE(same_bits(haptics::particle_value(got.particles[i], c),
                              haptics::particle_value(frames[f][i], c)))
            << f << " " << i << " " << haptics::particle_fields()[c];
  }
}

// A recording in the format before issue 17 (a header without
// "particle_fields", samples and events only), built byte by byte as that
// writer wrote it: it reads completely, with no particles, and replays with
// the 18 columns alone.
TEST(Recording, AnOldFormatRecordingStaysReadable) {
  auto u32 = [](std::string& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
  };
  auto u64 = [](std::string& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
  };
  auto record = [&](std::string& out, char type, const std::string& payload) {
    std::string r;
    u32(r, std::uint32_t(payload.size() + 1));
    r.push_back(type);
    r += payload;
    u32(r, haptics::crc32(r.data(), r.size()));
    out += r;
  };
  std::string header =
      "{\"format\":\"telenano-recording\",\"version\":1,\"mode\":\"tele-touch\",\"preset\":\"thesis-6.7.1\","
      "\"sample_columns\":[\"t_s\",\"x_m_m\",\"F_m_N\",\"x_s_m\",\"F_s_N\",\"alpha_p_x_m_m\",\"alpha_f_F_s_N\","
      "\"tau_m_N\",\"fault\",\"x_mr_m\",\"gap_m\",\"deflection_V\",\"surface_height_m\",\"tip_x_m\",\"tip_y_m\","
      "\"stage_z_m\",\"compute_s\",\"contact\"]}";
  std::string file = std::string("TNREC01\n", 8);
  u32(file, std::uint32_t(header.size()));
  file += header;
  u32(file, haptics::crc32(header.data(), header.size()));
  for (int k = 0; k < 3; ++k) {
    std::string payload;
    for (int c = 0; c < 18; ++c) {
      const double v = c == 0 ? 0.001 * k : c == 3 ? -1e-9 * k : 0.0;
      std::uint64_t bits;
      std::memcpy(&bits, &v, 8);
      u64(payload, bits);
    }
    record(file, 1, payload);
  }
  std::string end;
  u64(end, 3);
  u64(end, 0);
  record(file, 3, end);
  const std::string path = temp_path("old-format.tnrec");
  std::ofstream(path, std::ios::binary) << file;

  const haptics::Recording rec = haptics::read_recording(path);
  EXPECT_TRUE(rec.complete()) << rec.tail;
  ASSERT_EQ(rec.samples.size(), 3u);
  EXPECT_EQ(rec.samples[2].slave_x_m, -2e-9);
  EXPECT_TRUE(rec.particle_frames.empty());
  const std::string csv = temp_path("old-format.csv");
  const auto result = test_cli::run({"replay", path, "-o", csv});
  ASSERT_EQ(result.status, 0) << result.err;
  const json::Value summary = json::parse(result.out);
  EXPECT_EQ(summary.find("mode")->as_string(), "tele-touch");
  EXPECT_EQ(summary.find("particles")->as_number(), 0);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  // Today's columns (the newer ones read as 0), no particle columns.
  EXPECT_EQ(line.rfind(
                "t_s,x_m_m,F_m_N,x_s_m,F_s_N,alpha_p_x_m_m,alpha_f_F_s_N,tau_m_N,fault,x_mr_m,gap_m,deflection_V,"
                "surface_height_m,tip_x_m,tip_y_m,stage_z_m,compute_s,contact",
                0),
            0u)
      << line;
  EXPECT_EQ(line.find("p0_"), std::string::npos) << line;
}

// The link's delay per sample (docs/network.md, "Recording"): a column of
// its own, and a file from before it (18 columns, no link_delay_s) still
// reads, its delay 0 and every other value in place.
TEST(Recording, LinkDelayColumnRoundTripsAndOlderFilesReadWithoutIt) {
  TeleopRecord row{};
  row.t_s = 0.25, row.slave_F_N = 2.5e-7, row.link_delay_s = 0.1015;
  const std::string path = write_recording("delay.tnrec", {row});
  const haptics::Recording back = haptics::read_recording(path);
  ASSERT_EQ(back.samples.size(), 1u);
  EXPECT_EQ(back.samples[0].link_delay_s, 0.1015);
  EXPECT_EQ(haptics::sample_columns()[18], std::string("link_delay_s"));

  std::string header = "{\"sample_columns\": [";
  for (std::size_t c = 0; c < 18; ++c) header += std::string(c ? "," : "") + "\"" + haptics::sample_columns()[c] + "\"";
  header += "]}";
  std::string file = "TNREC01\n";
  const auto put_u32 = [](std::string& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(char(v >> (8 * i)));
  };
  put_u32(file, std::uint32_t(header.size()));
  file += header;
  put_u32(file, haptics::crc32(header.data(), header.size()));
  std::string record;
  put_u32(record, 1 + 18 * 8);
  record.push_back(char(1));  // a sample
  for (std::size_t c = 0; c < 18; ++c) {
    const double v = c == 4 ? 2.5e-7 : 0.0;  // F_s_N
    char bytes[8];
    std::memcpy(bytes, &v, 8);  // little-endian on this machine, as the format is
    record.append(bytes, 8);
  }
  put_u32(record, haptics::crc32(record.data(), record.size()));
  file += record;
  const std::string old = temp_path("before-delay.tnrec");
  std::ofstream(old, std::ios::binary) << file;
  const haptics::Recording older = haptics::read_recording(old);
  ASSERT_EQ(older.samples.size(), 1u);
  EXPECT_EQ(older.samples[0].slave_F_N, 2.5e-7);
  EXPECT_EQ(older.samples[0].link_delay_s, 0.0);
  EXPECT_TRUE(older.lost.empty());
}

// The Nanonis message format against the document's own worked examples
// (../shared/rig/nanonis-tcp-protocol.txt, "Examples": FolMe.XYPosGet and
// FolMe.XYPosSet, request and response byte for byte), and the checks every
// reader makes. Exact comparisons: these are bytes, not measurements.
#include <gtest/gtest.h>

#include "haptics/nanonis/functions.hpp"
#include "haptics/nanonis/protocol.hpp"

namespace telenano::nanonis {
namespace {

// "Return the tip position": the request, header and body as printed.
const char* kXYPosGetRequest =
    "466F 6C4D 652E 5859 506F 7347 6574 0000 0000 0000 0000 0000 0000 0000 0000 0000"  // FolMe.XYPosGet
    "0000 0004"                                                                           // body size 4
    "0001"                                                                                // send response back
    "0000"                                                                                // not used
    "0000 0001";                                                                          // wait for newest data
// Its response: X = 5 nm, Y = -5 nm, no error.
const char* kXYPosGetResponse =
    "466F 6C4D 652E 5859 506F 7347 6574 0000 0000 0000 0000 0000 0000 0000 0000 0000"
    "0000 0018"
    "0000 0000"
    "3E35 798E E230 8C3A"
    "BE35 798E E230 8C3A"
    "0000 0000"
    "0000 0000";
// "Change the tip position": X = 10 nm, Y = 15 nm, wait end of move.
const char* kXYPosSetRequest =
    "466F 6C4D 652E 5859 506F 7353 6574 0000 0000 0000 0000 0000 0000 0000 0000 0000"
    "0000 0014"
    "0001"
    "0000"
    "3E45 798E E230 8C3A"
    "3E50 1B2B 29A4 692B"
    "0000 0001";
const char* kXYPosSetResponse =
    "466F 6C4D 652E 5859 506F 7353 6574 0000 0000 0000 0000 0000 0000 0000 0000 0000"
    "0000 0008"
    "0000 0000"
    "0000 0000"
    "0000 0000";

std::vector<std::uint8_t> body_of(const std::vector<std::uint8_t>& message) {
  return std::vector<std::uint8_t>(message.begin() + kHeaderSize, message.end());
}

TEST(NanonisProtocol, XYPosGetRequestIsTheDocumentsBytes) {
  Writer w;
  fn::FolMeXYPosGet::Args{1}.write(w);
  EXPECT_EQ(encode_request(fn::FolMeXYPosGet::name, w.data()), from_hex(kXYPosGetRequest));
}

TEST(NanonisProtocol, XYPosGetResponseDecodesToFiveNanometres) {
  const auto message = from_hex(kXYPosGetResponse);
  ASSERT_EQ(message.size(), 64u);
  const ResponseHeader h = decode_response_header(std::span<const std::uint8_t, kHeaderSize>(message.data(), kHeaderSize));
  EXPECT_EQ(h.command, "FolMe.XYPosGet");
  EXPECT_EQ(h.body_size, 24);  // X (8) + Y (8) + error status (4) + error size (4)
  const auto body = body_of(message);
  Reader r(body);
  const auto xy = fn::FolMeXYPosGet::Returns::read(r);
  EXPECT_EQ(xy.x_m, 5e-9);   // the document's 3E35798EE2308C3A is the double nearest 5e-9
  EXPECT_EQ(xy.y_m, -5e-9);
  const ErrorSection e = read_error(r);
  EXPECT_FALSE(e.error);
  EXPECT_TRUE(e.description.empty());
}

TEST(NanonisProtocol, XYPosGetResponseIsWhatTheServerWrites) {
  Writer w;
  fn::FolMeXYPosGet::Returns{5e-9, -5e-9}.write(w);
  EXPECT_EQ(encode_response(fn::FolMeXYPosGet::name, w.data()), from_hex(kXYPosGetResponse));
}

TEST(NanonisProtocol, XYPosSetRequestAndResponseAreTheDocumentsBytes) {
  Writer w;
  fn::FolMeXYPosSet::Args{10e-9, 15e-9, 1}.write(w);
  EXPECT_EQ(encode_request(fn::FolMeXYPosSet::name, w.data()), from_hex(kXYPosSetRequest));
  EXPECT_EQ(encode_response(fn::FolMeXYPosSet::name, {}), from_hex(kXYPosSetResponse));
  // And back: the server reads the document's request.
  const auto request = from_hex(kXYPosSetRequest);
  const RequestHeader h = decode_request_header(std::span<const std::uint8_t, kHeaderSize>(request.data(), kHeaderSize));
  EXPECT_EQ(h.command, "FolMe.XYPosSet");
  EXPECT_EQ(h.body_size, 20);
  EXPECT_TRUE(h.send_response);
  const auto body = body_of(request);
  Reader r(body);
  const auto a = fn::FolMeXYPosSet::Args::read(r);
  EXPECT_EQ(a.x_m, 10e-9);
  EXPECT_EQ(a.y_m, 15e-9);
  EXPECT_EQ(a.wait_end_of_move, 1u);
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(NanonisProtocol, NumbersAreBigEndian) {
  Writer w;
  w.u16(0x0102).u32(0x03040506).i32(-2).f32(1.0f).f64(-2.0);
  EXPECT_EQ(to_hex(w.data()), "0102 0304 0506 FFFF FFFE 3F80 0000 C000 0000 0000 0000");
}

TEST(NanonisProtocol, StringsAndArraysCarryTheirSizes) {
  // Signals.NamesGet: the array's size in bytes, its count, then each string with its size.
  Writer w;
  fn::SignalsNamesGet::Returns{{"Z (m)", "Bias (V)"}}.write(w);
  EXPECT_EQ(to_hex(w.data()),
            "0000 0015 0000 0002 0000 0005 5A20 286D 2900 0000 0842 6961 7320 2856 29");  // 21 = 4 + 5 + 4 + 8
  Reader r(w.data());
  EXPECT_EQ(fn::SignalsNamesGet::Returns::read(r).names, (std::vector<std::string>{"Z (m)", "Bias (V)"}));
}

TEST(NanonisProtocol, ALyingNamesArraySizeIsRefused) {
  Writer w;
  w.i32(99).i32(1).string("Z (m)");  // 99 bytes claimed, 9 sent
  Reader r(w.data());
  EXPECT_THROW(fn::SignalsNamesGet::Returns::read(r), ProtocolError);
}

TEST(NanonisProtocol, ReaderNeverReadsPastTheEnd) {
  const std::vector<std::uint8_t> three = {0, 0, 1};
  Reader a(three);
  EXPECT_THROW(a.u32(), ProtocolError);
  // A string claiming more bytes than the body has.
  Writer w;
  w.i32(1000).bytes("abc");
  Reader b(w.data());
  EXPECT_THROW(b.string(), ProtocolError);
  // An array count that cannot fit.
  Writer c;
  c.i32(1 << 30);
  Reader rc(c.data());
  EXPECT_THROW(rc.f32s(rc.i32()), ProtocolError);
  Writer d;
  d.i32(-1);
  Reader rd(d.data());
  EXPECT_THROW(rd.strings(rd.i32()), ProtocolError);
}

TEST(NanonisProtocol, ErrorSectionMustEndTheBody) {
  Writer w;
  write_error(w, {true, "Z-controller must be switched OFF"});
  Reader ok(w.data());
  const ErrorSection e = read_error(ok);
  EXPECT_TRUE(e.error);
  EXPECT_EQ(e.description, "Z-controller must be switched OFF");
  w.u32(7);  // trailing bytes
  Reader trailing(w.data());
  EXPECT_THROW(read_error(trailing), ProtocolError);
  Writer status;
  status.u32(2).i32(0);  // a status other than 0 or 1
  Reader bad(status.data());
  EXPECT_THROW(read_error(bad), ProtocolError);
}

TEST(NanonisProtocol, HeadersAreChecked) {
  auto header = from_hex(kXYPosGetRequest);
  header.resize(kHeaderSize);
  const auto decode = [](const std::vector<std::uint8_t>& h) {
    return decode_request_header(std::span<const std::uint8_t, kHeaderSize>(h.data(), kHeaderSize));
  };
  EXPECT_NO_THROW(decode(header));
  auto garbage_after_name = header;
  garbage_after_name[20] = 'x';  // inside the NUL padding
  EXPECT_THROW(decode(garbage_after_name), ProtocolError);
  auto negative = header;
  negative[32] = 0x80;  // body size < 0
  EXPECT_THROW(decode(negative), ProtocolError);
  auto flag = header;
  flag[37] = 2;  // send response back is 0 or 1
  EXPECT_THROW(decode(flag), ProtocolError);
  auto empty = header;
  empty[0] = 0;
  EXPECT_THROW(decode(empty), ProtocolError);
  EXPECT_THROW(encode_request(std::string(33, 'A'), {}), ProtocolError);  // names are at most 32 bytes
  EXPECT_NO_THROW(encode_request(std::string(32, 'A'), {}));
}

TEST(NanonisProtocol, ScanDataIsRowsTimesColumnsFloats) {
  fn::ScanFrameDataGrab::Returns x;
  x.channel_name = "Z";
  x.rows = 2, x.columns = 3;
  x.data = {1, 2, 3, 4, 5, 6};
  x.direction_up = 1;
  Writer w;
  x.write(w);
  EXPECT_EQ(w.data().size(), 4u + 1 + 4 + 4 + 6 * 4 + 4);
  Reader r(w.data());
  const auto y = fn::ScanFrameDataGrab::Returns::read(r);
  EXPECT_EQ(y.data, x.data);
  EXPECT_EQ(y.direction_up, 1u);
  // A frame larger than any body: refused before allocating.
  Writer huge;
  huge.string("Z").i32(1 << 20).i32(1 << 20);
  Reader rh(huge.data());
  EXPECT_THROW(fn::ScanFrameDataGrab::Returns::read(rh), ProtocolError);
}

}  // namespace
}  // namespace telenano::nanonis

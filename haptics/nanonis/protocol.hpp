// The SPECS Nanonis TCP programming interface, message format
// (../shared/rig/nanonis-tcp-protocol.txt, "General"): every message is a
// 40-byte header and a body; numbers are big-endian.
//   request header:  command name (32 bytes, NUL-padded) | body size (int32)
//                    | send response back (uint16) | 2 unused bytes (0)
//   response header: command name (32 bytes)  | body size (int32) | 4 unused bytes (0)
//   response body:   the function's return arguments, then the error section:
//                    error status (uint32, 1 = error) | description size (int32)
//                    | description (that many bytes)
// Strings in a body are an int32 byte count and the bytes (no NUL). Arrays'
// counts are separate arguments before them (each function says which).
// Writer and Reader encode and decode bodies; Reader checks every read
// against what is left, so a short or lying message is a ProtocolError,
// never a read past the end.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace telenano::nanonis {

constexpr std::size_t kHeaderSize = 40;
constexpr std::size_t kCommandNameSize = 32;
// The largest body this implementation accepts (a 1024 x 1024 float32 scan is 4 MiB).
constexpr std::int32_t kMaxBodySize = 64 << 20;

// A message that breaks the format (a malformed header or body).
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Big-endian body encoder.
class Writer {
 public:
  Writer& u16(std::uint16_t v);
  Writer& u32(std::uint32_t v);
  Writer& i32(std::int32_t v);
  Writer& f32(float v);
  Writer& f64(double v);
  Writer& bytes(std::string_view s);           // raw bytes, no count
  Writer& string(std::string_view s);          // int32 byte count + bytes
  Writer& f32s(std::span<const float> v);      // the elements only
  Writer& i32s(std::span<const std::int32_t> v);
  Writer& strings(const std::vector<std::string>& v);  // each as string()
  const std::vector<std::uint8_t>& data() const { return data_; }
  std::vector<std::uint8_t> take() { return std::move(data_); }

 private:
  void put(std::uint64_t v, int n);
  std::vector<std::uint8_t> data_;
};

// The byte size of a 1D string array as sent (each element: 4 + its length).
std::int32_t string_array_bytes(const std::vector<std::string>& v);

// Big-endian body decoder over a span it does not own.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> data) : data_(data) {}
  std::uint16_t u16();
  std::uint32_t u32();
  std::int32_t i32();
  float f32();
  double f64();
  std::string bytes(std::size_t n);
  std::string string();                        // int32 count + bytes
  std::vector<float> f32s(std::int32_t count);
  std::vector<std::int32_t> i32s(std::int32_t count);
  std::vector<std::string> strings(std::int32_t count);
  std::size_t remaining() const { return data_.size() - at_; }
  std::size_t offset() const { return at_; }

 private:
  std::uint64_t get(int n);
  void need(std::size_t n, const char* what) const;
  std::span<const std::uint8_t> data_;
  std::size_t at_ = 0;
};

struct RequestHeader {
  std::string command;
  std::int32_t body_size = 0;
  bool send_response = true;
};
struct ResponseHeader {
  std::string command;
  std::int32_t body_size = 0;
};

// ProtocolError for a name longer than 32 bytes or with a NUL in it.
std::array<std::uint8_t, kHeaderSize> encode_request_header(const RequestHeader& header);
std::array<std::uint8_t, kHeaderSize> encode_response_header(const ResponseHeader& header);
// ProtocolError for a name that is not NUL-padded printable ASCII, a body
// size outside [0, kMaxBodySize], a send-response flag other than 0 or 1.
RequestHeader decode_request_header(std::span<const std::uint8_t, kHeaderSize> bytes);
ResponseHeader decode_response_header(std::span<const std::uint8_t, kHeaderSize> bytes);

// The error section at the end of every response body.
struct ErrorSection {
  bool error = false;
  std::string description;
};
void write_error(Writer& w, const ErrorSection& e);
// Reads it and checks that it ends the body (ProtocolError otherwise).
ErrorSection read_error(Reader& r);

// Whole messages: header followed by body.
std::vector<std::uint8_t> encode_request(std::string_view command, const std::vector<std::uint8_t>& body,
                                         bool send_response = true);
// Return arguments, then the error section.
std::vector<std::uint8_t> encode_response(std::string_view command, const std::vector<std::uint8_t>& returns,
                                          const ErrorSection& error = {});

// Hex text as the document prints it ("466F 6C4D ..."; spaces ignored),
// for tests and logs.
std::vector<std::uint8_t> from_hex(std::string_view hex);
std::string to_hex(std::span<const std::uint8_t> bytes);

}  // namespace telenano::nanonis

#include "haptics/nanonis/protocol.hpp"

#include <bit>
#include <cctype>
#include <cstring>

namespace telenano::nanonis {

// ---- Writer ----------------------------------------------------------------------

void Writer::put(std::uint64_t v, int n) {
  for (int i = n - 1; i >= 0; --i) data_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
Writer& Writer::u16(std::uint16_t v) { return put(v, 2), *this; }
Writer& Writer::u32(std::uint32_t v) { return put(v, 4), *this; }
Writer& Writer::i32(std::int32_t v) { return put(static_cast<std::uint32_t>(v), 4), *this; }
Writer& Writer::f32(float v) { return put(std::bit_cast<std::uint32_t>(v), 4), *this; }
Writer& Writer::f64(double v) { return put(std::bit_cast<std::uint64_t>(v), 8), *this; }
Writer& Writer::bytes(std::string_view s) {
  data_.insert(data_.end(), s.begin(), s.end());
  return *this;
}
Writer& Writer::string(std::string_view s) { return i32(static_cast<std::int32_t>(s.size())).bytes(s); }
Writer& Writer::f32s(std::span<const float> v) {
  for (float x : v) f32(x);
  return *this;
}
Writer& Writer::i32s(std::span<const std::int32_t> v) {
  for (std::int32_t x : v) i32(x);
  return *this;
}
Writer& Writer::strings(const std::vector<std::string>& v) {
  for (const auto& s : v) string(s);
  return *this;
}

std::int32_t string_array_bytes(const std::vector<std::string>& v) {
  std::size_t n = 0;
  for (const auto& s : v) n += 4 + s.size();
  return static_cast<std::int32_t>(n);
}

// ---- Reader ----------------------------------------------------------------------

void Reader::need(std::size_t n, const char* what) const {
  if (n > remaining())
    throw ProtocolError(std::string("body ends at byte ") + std::to_string(data_.size()) + " inside " + what +
                        " (needs " + std::to_string(n) + " bytes at byte " + std::to_string(at_) + ")");
}
std::uint64_t Reader::get(int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | data_[at_++];
  return v;
}
std::uint16_t Reader::u16() { return need(2, "a uint16"), static_cast<std::uint16_t>(get(2)); }
std::uint32_t Reader::u32() { return need(4, "a uint32"), static_cast<std::uint32_t>(get(4)); }
std::int32_t Reader::i32() { return need(4, "an int32"), static_cast<std::int32_t>(static_cast<std::uint32_t>(get(4))); }
float Reader::f32() { return need(4, "a float32"), std::bit_cast<float>(static_cast<std::uint32_t>(get(4))); }
double Reader::f64() { return need(8, "a float64"), std::bit_cast<double>(get(8)); }
std::string Reader::bytes(std::size_t n) {
  need(n, "a string");
  std::string s(reinterpret_cast<const char*>(data_.data() + at_), n);
  at_ += n;
  return s;
}
std::string Reader::string() {
  const std::int32_t n = i32();
  if (n < 0) throw ProtocolError("negative string size " + std::to_string(n) + " at byte " + std::to_string(at_ - 4));
  return bytes(static_cast<std::size_t>(n));
}
std::vector<float> Reader::f32s(std::int32_t count) {
  if (count < 0) throw ProtocolError("negative array size " + std::to_string(count));
  need(4 * std::size_t(count), "a float32 array");
  std::vector<float> v(static_cast<std::size_t>(count));
  for (float& x : v) x = f32();
  return v;
}
std::vector<std::int32_t> Reader::i32s(std::int32_t count) {
  if (count < 0) throw ProtocolError("negative array size " + std::to_string(count));
  need(4 * std::size_t(count), "an int32 array");
  std::vector<std::int32_t> v(static_cast<std::size_t>(count));
  for (auto& x : v) x = i32();
  return v;
}
std::vector<std::string> Reader::strings(std::int32_t count) {
  if (count < 0) throw ProtocolError("negative array size " + std::to_string(count));
  // Each element needs at least its 4-byte size: bound the count first.
  need(4 * std::size_t(count), "a string array");
  std::vector<std::string> v;
  v.reserve(static_cast<std::size_t>(count));
  for (std::int32_t i = 0; i < count; ++i) v.push_back(string());
  return v;
}

// ---- Headers ---------------------------------------------------------------------

namespace {

void put_name(std::uint8_t* out, std::string_view name) {
  if (name.empty() || name.size() > kCommandNameSize || name.find('\0') != std::string_view::npos)
    throw ProtocolError("command name '" + std::string(name) + "' is not 1 to 32 characters");
  std::memset(out, 0, kCommandNameSize);
  std::memcpy(out, name.data(), name.size());
}

void put32(std::uint8_t* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

std::uint32_t get32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

// The name: printable ASCII, then NUL padding to 32 bytes.
std::string get_name(const std::uint8_t* p) {
  std::size_t n = 0;
  while (n < kCommandNameSize && p[n] != 0) ++n;
  if (n == 0) throw ProtocolError("header: empty command name");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isprint(p[i])) throw ProtocolError("header: command name byte " + std::to_string(i) + " is not printable");
  for (std::size_t i = n; i < kCommandNameSize; ++i)
    if (p[i] != 0) throw ProtocolError("header: command name not NUL-padded (byte " + std::to_string(i) + ")");
  return std::string(reinterpret_cast<const char*>(p), n);
}

std::int32_t get_body_size(const std::uint8_t* p) {
  const auto size = static_cast<std::int32_t>(get32(p));
  if (size < 0 || size > kMaxBodySize)
    throw ProtocolError("header: body size " + std::to_string(size) + " outside [0, " + std::to_string(kMaxBodySize) + "]");
  return size;
}

}  // namespace

std::array<std::uint8_t, kHeaderSize> encode_request_header(const RequestHeader& h) {
  std::array<std::uint8_t, kHeaderSize> out{};
  put_name(out.data(), h.command);
  put32(out.data() + 32, static_cast<std::uint32_t>(h.body_size));
  out[36] = 0, out[37] = h.send_response ? 1 : 0;
  return out;
}

std::array<std::uint8_t, kHeaderSize> encode_response_header(const ResponseHeader& h) {
  std::array<std::uint8_t, kHeaderSize> out{};
  put_name(out.data(), h.command);
  put32(out.data() + 32, static_cast<std::uint32_t>(h.body_size));
  return out;
}

RequestHeader decode_request_header(std::span<const std::uint8_t, kHeaderSize> b) {
  RequestHeader h;
  h.command = get_name(b.data());
  h.body_size = get_body_size(b.data() + 32);
  const unsigned flag = (unsigned(b[36]) << 8) | b[37];
  if (flag > 1) throw ProtocolError("header: send-response flag " + std::to_string(flag) + " is not 0 or 1");
  h.send_response = flag == 1;
  return h;
}

ResponseHeader decode_response_header(std::span<const std::uint8_t, kHeaderSize> b) {
  ResponseHeader h;
  h.command = get_name(b.data());
  h.body_size = get_body_size(b.data() + 32);
  return h;
}

// ---- Error section and messages --------------------------------------------------

void write_error(Writer& w, const ErrorSection& e) {
  w.u32(e.error ? 1 : 0).i32(static_cast<std::int32_t>(e.description.size())).bytes(e.description);
}

ErrorSection read_error(Reader& r) {
  ErrorSection e;
  const std::uint32_t status = r.u32();
  if (status > 1) throw ProtocolError("error status " + std::to_string(status) + " is not 0 or 1");
  e.error = status == 1;
  e.description = r.string();
  if (r.remaining() != 0)
    throw ProtocolError(std::to_string(r.remaining()) + " bytes after the error section (at byte " +
                        std::to_string(r.offset()) + ")");
  return e;
}

std::vector<std::uint8_t> encode_request(std::string_view command, const std::vector<std::uint8_t>& body, bool send_response) {
  const auto header = encode_request_header({std::string(command), static_cast<std::int32_t>(body.size()), send_response});
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

std::vector<std::uint8_t> encode_response(std::string_view command, const std::vector<std::uint8_t>& returns,
                                          const ErrorSection& error) {
  Writer w;
  w.bytes(std::string_view(reinterpret_cast<const char*>(returns.data()), returns.size()));
  write_error(w, error);
  const auto header = encode_response_header({std::string(command), static_cast<std::int32_t>(w.data().size())});
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.insert(out.end(), w.data().begin(), w.data().end());
  return out;
}

std::vector<std::uint8_t> from_hex(std::string_view hex) {
  std::vector<std::uint8_t> out;
  int nibble = -1;
  for (char c : hex) {
    int v;
    if (c >= '0' && c <= '9') v = c - '0';
    else if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
    else if (std::isspace(static_cast<unsigned char>(c))) continue;
    else throw ProtocolError(std::string("not a hex digit: '") + c + "'");
    if (nibble < 0) nibble = v;
    else out.push_back(static_cast<std::uint8_t>(nibble * 16 + v)), nibble = -1;
  }
  if (nibble >= 0) throw ProtocolError("odd number of hex digits");
  return out;
}

std::string to_hex(std::span<const std::uint8_t> bytes) {
  static const char* digits = "0123456789ABCDEF";
  std::string s;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (i && i % 2 == 0) s += ' ';
    s += digits[bytes[i] >> 4];
    s += digits[bytes[i] & 15];
  }
  return s;
}

}  // namespace telenano::nanonis

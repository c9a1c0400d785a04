// libFuzzer target: the plain-text matrix reader, then a write and re-read of
// whatever it accepted (the text form round-trips exactly).
#include "physics/io/text_matrix.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace telenano;
  const auto read = fuzz::accepted([&] { return io::read_text_matrix_bytes({data, size}, "fuzz.txt"); });
  if (!read) return 0;
  const core::AfmFile& file = *read;
  fuzz::check_valid(file);
  const std::string text = io::text_matrix_string(file.channels[0]);
  const auto again = io::read_text_matrix_bytes(
      {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, "rewritten.txt");
  fuzz::check_same(file.channels[0], again.channels.at(0));
  return 0;
}

// libFuzzer target: the Gwyddion Simple Field reader, then a write and
// re-read of whatever it accepted (float32 samples round-trip exactly).
#include "physics/io/gsf.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace telenano;
  const auto read = fuzz::accepted([&] { return io::read_gsf_bytes({data, size}, "fuzz.gsf"); });
  if (!read) return 0;
  const core::AfmFile& file = *read;
  fuzz::check_valid(file);
  core::HeightMap map = file.channels[0];
  // Values that are not float32 (prefixed units scale them) are rounded first.
  for (double& v : map.data) v = double(float(v));
  const auto again = io::read_gsf_bytes(io::gsf_bytes(map), "rewritten.gsf");
  fuzz::check_same(map, again.channels.at(0));
  return 0;
}

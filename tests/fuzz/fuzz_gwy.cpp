// libFuzzer target: the Gwyddion .gwy reader (GWYP and GWYO), then a write
// and re-read of whatever it accepted.
#include "physics/io/gwy.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace telenano;
  const auto read = fuzz::accepted([&] { return io::read_gwy_bytes({data, size}, "fuzz.gwy"); });
  if (!read) return 0;
  const core::AfmFile& file = *read;
  fuzz::check_valid(file);
  const auto bytes = io::gwy_bytes(file.channels);
  const auto again = io::read_gwy_bytes(bytes, "rewritten.gwy");
  if (again.channels.size() != file.channels.size()) fuzz::finding("re-read changed the channel count");
  for (std::size_t k = 0; k < file.channels.size(); ++k) {
    fuzz::check_same(file.channels[k], again.channels[k]);
    if (file.channels[k].title != again.channels[k].title) fuzz::finding("re-read changed a title");
  }
  return 0;
}

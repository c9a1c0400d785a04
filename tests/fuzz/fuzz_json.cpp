// libFuzzer target: the JSON reader behind image sidecars and parameter
// files; whatever it accepts must dump and parse back to the same text.
#include <string_view>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace telenano;
  json::Value value;
  try {
    value = json::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  const std::string once = value.dump();
  const std::string twice = json::parse(once, "dumped.json").dump();
  if (once != twice) fuzz::finding("dump/parse/dump is not stable");
  return 0;
}

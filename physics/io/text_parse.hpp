// Small strict text-parsing helpers shared by the text-header readers.
#pragma once

#include <optional>
#include <string_view>

namespace telenano::io {

std::string_view trim(std::string_view s);
// The whole (trimmed) text as a number; nullopt otherwise. Locale-independent.
std::optional<double> parse_number(std::string_view s);
std::optional<long long> parse_whole_integer(std::string_view s);

}  // namespace telenano::io

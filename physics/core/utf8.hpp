// UTF-8 at the edges: checking text taken from files and the command line,
// and making any bytes safe to print. Every message and JSON string that
// carries bytes from an input goes through printable() (messages) or the
// JSON writer (which escapes the same code points), so that a newline in a
// file's object name cannot split a one-line error and an ESC [ 2 J cannot
// clear the user's terminal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace telenano::core {

// Length of the well-formed UTF-8 sequence at text[at] (RFC 3629: no
// overlongs, no surrogates, at most U+10FFFF) and its code point in *cp;
// 0 when the bytes there are not one.
std::size_t utf8_sequence(std::string_view text, std::size_t at, std::uint32_t* cp);

// True when all of `text` is well-formed UTF-8; else the offset of the first
// bad byte in *bad_at (when given).
bool is_valid_utf8(std::string_view text, std::size_t* bad_at = nullptr);

// Code points a terminal acts on or that reorder text: C0 controls, DEL,
// C1 controls, and the bidirectional overrides and isolates (U+202A-U+202E,
// U+2066-U+2069).
bool is_unsafe_code_point(std::uint32_t cp);

// The text on one line with nothing a terminal would act on: tab, newline
// and carriage return as \t \n \r, other unsafe code points as \xHH (bytes
// below 0x80) or \u{HHHH}, bytes that are not UTF-8 as \xHH. Printable
// UTF-8 (µ, Å, ...) is kept as it is.
std::string printable(std::string_view text);

}  // namespace telenano::core

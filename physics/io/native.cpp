#include "physics/io/native.hpp"

#include <cstring>

#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"
#include "physics/io/csv_writer.hpp"
#include "physics/io/file_bytes.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
#include "physics/io/text_matrix.hpp"

namespace telenano::io {

const char* format_name(NativeFormat format) {
  switch (format) {
    case NativeFormat::kGwy:
      return "gwy";
    case NativeFormat::kGsf:
      return "gsf";
    case NativeFormat::kText:
      return "txt";
    case NativeFormat::kCsv:
      return "csv";
  }
  return "?";
}

std::optional<NativeFormat> format_for_extension(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".gwy") return NativeFormat::kGwy;
  if (ext == ".gsf") return NativeFormat::kGsf;
  if (ext == ".txt" || ext == ".asc" || ext == ".dat") return NativeFormat::kText;
  if (ext == ".csv") return NativeFormat::kCsv;
  return std::nullopt;
}

std::optional<NativeFormat> detect_native_format(const std::string& path) {
  // Throws the reason when it is missing, a directory, a FIFO, a device...
  const std::vector<std::uint8_t> bytes = core::read_file_head(path, 32);
  const char* head = reinterpret_cast<const char*>(bytes.data());
  const std::size_t got = bytes.size();
  if (got >= 4 && (std::memcmp(head, "GWYP", 4) == 0 || std::memcmp(head, "GWYO", 4) == 0)) return NativeFormat::kGwy;
  static constexpr char kGsfMagic[] = "Gwyddion Simple Field";
  if (got >= sizeof kGsfMagic - 1 && std::memcmp(head, kGsfMagic, sizeof kGsfMagic - 1) == 0) return NativeFormat::kGsf;
  return format_for_extension(path);
}

core::AfmFile read_native(const std::string& path) {
  const auto format = detect_native_format(path);
  if (!format) throw FileError(path, 0, "not a format telenano reads itself (.gwy, .gsf, .txt)");
  switch (*format) {
    case NativeFormat::kGwy:
      return read_gwy(path);
    case NativeFormat::kGsf:
      return read_gsf(path);
    case NativeFormat::kText:
      return read_text_matrix(path);
    case NativeFormat::kCsv:
      break;
  }
  throw FileError(path, 0, "CSV is an export format only; telenano does not read it back");
}

void write_native(const core::HeightMap& map, const std::string& path) {
  const auto format = format_for_extension(path);
  if (!format) throw InputError(path + ": unknown output extension (use .gwy, .gsf, .txt or .csv)");
  switch (*format) {
    case NativeFormat::kGwy:
      return write_gwy(map, path);
    case NativeFormat::kGsf:
      return write_gsf(map, path);
    case NativeFormat::kText:
      return write_text_matrix(map, path);
    case NativeFormat::kCsv:
      map.validate();
      return write_csv(map, path);
  }
}

void write_native(const core::AfmFile& file, const std::string& path) {
  if (file.channels.empty()) throw InputError(path + ": nothing to write (no channels)");
  const auto format = format_for_extension(path);
  if (format == NativeFormat::kGwy) return write_gwy(file, path);
  if (file.channels.size() > 1)
    throw InputError(path + ": " + std::to_string(file.channels.size()) +
                     " channels need .gwy; this format holds one (pick it with --channel)");
  write_native(file.channels.front(), path);
}

}  // namespace telenano::io

// Vendor formats (Bruker Nanoscope, NT-MDT, JPK, Park, ...) through the
// Gwyddion program, run as a subprocess (never linked: its licence stays
// its own): `gwyddion --identify FILE` names the format, then
// `gwyddion --convert-to-gwy=TMP.gwy FILE` converts it and io::read_gwy reads
// the result. The temporary folder is removed afterwards, also on errors.
// TELENANO_GWYDDION, when set, is the program to run instead of the
// `gwyddion` found in PATH.
#pragma once

#include <optional>
#include <string>

#include "physics/core/height_map.hpp"

namespace telenano::edge {

// The Gwyddion program to run, or "" when it is not installed.
std::string gwyddion_program();

// What to tell a user who needs Gwyddion and does not have it.
std::string gwyddion_install_hint();

// Gwyddion's module name for the file ("nt-mdt", "nanoscope", "gsffile"), or
// nullopt when it does not recognise it. Throws FileError when Gwyddion is
// absent or fails.
std::optional<std::string> gwyddion_identify(const std::string& path, double timeout_s = 30);

// Convert through Gwyddion and read the channels. The result's format is
// Gwyddion's module name. Throws telenano::FileError naming the file and the
// reason (not installed + how to install, not recognised, timed out, failed).
core::AfmFile import_with_gwyddion(const std::string& path, double timeout_s = 60);

}  // namespace telenano::edge

// Vendor formats (Bruker Nanoscope, NT-MDT, JPK, Park, ...) through the
// Gwyddion program, run as a subprocess (never linked: its licence stays
// its own): `gwyddion --identify FILE` names the format, then
// `gwyddion --convert-to-gwy=TMP.gwy FILE` converts it and io::read_gwy reads
// the result. TELENANO_GWYDDION, when set, is the program to run instead of
// the `gwyddion` found in PATH.
//
// A damaged file must not take the machine with it: Gwyddion runs in its own
// process group under limits derived from the input's size (CPU = the
// timeout, address space 512 MiB + 32x, output 64 MiB + 64x; subprocess.hpp),
// is killed on every exit path and signal, and its temporary folder
// ("telenano-gwy-<pid>-XXXXXX") goes with it (a folder left by a telenano
// killed with SIGKILL is removed by the next import). A failure reports what
// Gwyddion said about the file. A result is accepted only when it is
// plausible (each side at most 0.1 m, at most 32 samples per input byte).
// WSxM files whose header writes µ in Latin-1 come back from Gwyddion 2.62
// 1000 times too small; the header is text, so the sizes are corrected
// (app/edge/wsxm_header.hpp) with a warning.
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

// Gwyddion modules for plain pictures (generic TIFF, gdk-pixbuf): they give
// no physical size, so such a file is read as an image (with a sidecar or
// --size-m) rather than imported.
bool is_generic_image_module(const std::string& module);

// Convert through Gwyddion and read the channels. The result's format is
// Gwyddion's module name. Throws telenano::FileError naming the file and the
// reason (not installed + how to install, not recognised, timed out, failed).
core::AfmFile import_with_gwyddion(const std::string& path, double timeout_s = 60);

}  // namespace telenano::edge

// A scan on a Nanonis controller as a file (docs/rig.md): the path
// nanonis://HOST:PORT[/CHANNEL] names the controller's current scan frame,
// grabbed over its TCP interface (haptics/nanonis/scan.hpp: Scan.FrameGet,
// Scan.BufferGet, Scan.FrameDataGrab), so that `telenano info`, `convert`
// and the app's file viewer open it like any file on disk.
#pragma once

#include <string>

#include "physics/core/height_map.hpp"

namespace telenano::edge {

// True for a nanonis:// path.
bool is_controller_path(const std::string& path);
// The frame's first recorded channel (or CHANNEL, a signal index) as one
// channel in metres, row 0 the top line. telenano::FileError naming the
// path and why (no server, no such channel, a malformed reply).
core::AfmFile grab_controller_scan(const std::string& path);

}  // namespace telenano::edge

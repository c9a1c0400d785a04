// The controller's current scan frame, grabbed over the TCP interface
// (Scan.FrameGet for the frame, Scan.BufferGet for the recorded channels,
// Scan.FrameDataGrab for one channel's data), for the file viewer: a
// nanonis://HOST:PORT "file" opens like any other (app/edge/height_file).
#pragma once

#include <string>
#include <vector>

namespace telenano::nanonis {

struct ScanFrame {
  double center_x_m = 0, center_y_m = 0, width_m = 0, height_m = 0, angle_deg = 0;
  std::string channel_name;
  int channel_index = 0;
  int rows = 0, columns = 0;
  std::vector<float> data;  // rows x columns, row 0 the top line of the frame
};

// `channel` < 0: the first recorded channel. Throws LinkError, ProtocolError
// or ControllerError (haptics/nanonis/client.hpp).
ScanFrame grab_scan(const std::string& host, int port, int channel = -1, bool forward = true, double timeout_s = 5);

}  // namespace telenano::nanonis

// The slave chooser of the teleoperation panel (docs/user-guide.md, "The
// slave"): the kind (the simulator, the simulated DAQ rig, a rig file, a
// Nanonis controller, a telenano slave-serve across the link) and its
// address, Connect and Disconnect, and one line saying what the session
// drives, or why it could not connect. The text it builds is the --slave
// text the command line takes (haptics/slaves/slave_factory.hpp), opened
// by the same code (SessionHost::connect).
#pragma once

#include <string>

#include "app/gui/probe.hpp"
#include "app/gui/session_host.hpp"

namespace telenano::app::gui {

class SlaveChooser {
 public:
  // Draws the chooser; Connect and Disconnect act on `session`.
  void draw(SessionHost& session, UiProbe& probe);

 private:
  void take(const std::string& slave_text);  // the kind and address of a --slave text
  int kind_ = 0;
  char address_[256] = {};
  std::string shown_;  // the session's slave text the fields were last set from
};

}  // namespace telenano::app::gui

#include "app/cli/teleop_options.hpp"

namespace telenano::app {

TeleopBasics teleop_basics(const Args& args, haptics::ControllerKind controller, double duration_s) {
  TeleopBasics b;
  b.controller_name = args.choice("--controller", haptics::controller_name(controller), {"vi", "frs"});
  b.controller = b.controller_name == "vi" ? haptics::ControllerKind::VirtualImpedance
                                           : haptics::ControllerKind::ForceReflectingServo;
  b.duration_s = args.number("--duration-s", duration_s, 1e-3, 600);
  b.rate_hz = args.number("--rate-hz", 1000, 100, 10000);
  return b;
}

}  // namespace telenano::app

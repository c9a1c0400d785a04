#include "app/cli/scaling_inputs.hpp"

#include "app/cli/params_cli.hpp"
#include <algorithm>

#include "haptics/devices/linear_motor.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

namespace {

// An option that sets one limit: its name, value and help, the field and
// its bounds; declared and read from the same entry.
template <class Limits>
struct LimitOption {
  const char* option;
  const char* value_name;
  const char* help;
  double Limits::*field;
  double min, max;
};

using haptics::MasterLimits;
using haptics::SlaveLimits;
// The slave's stage (then --open-loop), its cantilever and electronics, the
// master's device: in --help's order.
const LimitOption<SlaveLimits> kSlaveStage[] = {
    {"--H-m", "M", "initial tip height above the contact point H [m] (default 0.1e-6)", &SlaveLimits::H_m, 0, 1e-3},
    {"--delta-max-m", "M", "largest indentation delta_max [m] (default 0.3e-6; at most deflection limit * S)",
     &SlaveLimits::delta_max_m, 0, 1e-3},
    {"--delta-p-m", "M", "stage positioning resolution delta_p [m] (default 10e-9)", &SlaveLimits::delta_p_m, 1e-12, 1e-3},
};
const LimitOption<SlaveLimits> kSlaveSensor[] = {
    {"--k-c-N-per-m", "K", "cantilever stiffness k_c [N/m] (default 8)", &SlaveLimits::k_c_N_per_m, 1e-4, 1e4},
    {"--S-m-per-V", "S", "deflection sensitivity S [m/V] (default 0.033e-6)", &SlaveLimits::S_m_per_V, 1e-12, 1e-3},
    {"--deflection-limit-V", "V", "deflection electronics saturation [V] (default 10)", &SlaveLimits::deflection_limit_V,
     1e-3, 1e3},
    {"--noise-pp-V", "V", "peak-to-peak deflection noise e_c [V] (default 0.05)", &SlaveLimits::noise_pp_V, 1e-9, 1e3},
    {"--f-s-min-N", "F", "slave force span, lower end [N] (default -0.6e-6)", &SlaveLimits::f_s_min_N, -1, 1},
    {"--f-s-max-N", "F", "slave force span, upper end [N] (default 2.6e-6)", &SlaveLimits::f_s_max_N, -1, 1},
};
const LimitOption<MasterLimits> kMaster[] = {
    {"--master-range-m", "M", "master travel [m] (default 0.02)", &MasterLimits::range_m, 1e-6, 10},
    {"--master-delta-p-m", "M", "master position resolution [m] (default 40e-6)", &MasterLimits::delta_p_m, 1e-12, 1},
    {"--master-f-max-N", "F", "master force range, upper end [N] (default 18)", &MasterLimits::f_max_N, -1e4, 1e4},
    {"--master-f-min-N", "F", "master force range, lower end [N] (default -18)", &MasterLimits::f_min_N, -1e4, 1e4},
    {"--master-delta-f-N", "F", "master force resolution [N] (default 0.1)", &MasterLimits::delta_f_N, 1e-9, 1e3},
    {"--bandwidth-hz", "F", "master bandwidth f_m of Eq. 5.6 [Hz] (default: computed from Table 4.1, 1.318 Hz)",
     &MasterLimits::bandwidth_Hz, 0, 1e6},
};

template <class Limits, std::size_t N>
void declare(Args& args, const LimitOption<Limits> (&options)[N]) {
  for (const auto& o : options) args.option(o.option, o.value_name, o.help);
}

template <class Limits, std::size_t N>
void read(const Args& args, const LimitOption<Limits> (&options)[N], Limits& limits) {
  for (const auto& o : options) limits.*o.field = args.number(o.option, limits.*o.field, o.min, o.max);
}

}  // namespace

void declare_scaling_options(Args& args) {
  add_param_options(args);  // --preset / --params / --set: k_c, S, deflection limit and noise, stage resolution
  declare(args, kSlaveStage);
  args.flag("--open-loop", "stage in open loop: the force resolution is the deflection noise only");
  declare(args, kSlaveSensor);
  declare(args, kMaster);
  args.option("--feature-m", "M", "feature length Delta_L of Eq. 5.6 [m] (default 10e-9)");
}

ScalingInputs read_scaling_options(const Args& args) {
  ScalingInputs in;
  in.master.bandwidth_Hz = haptics::position_loop(haptics::LinearMotorParams{}).bandwidth_Hz();
  haptics::SlaveLimits& s = in.slave;
  if (has_param_source(args)) {
    // From a parameter set: the cantilever, the electronics and the stage.
    const physics::Params p = params_from_args(args);
    in.preset = p.preset.empty() ? p.origin : p.preset;
    s = haptics::slave_limits(p);
  }
  read(args, kSlaveStage, s);
  if (args.has("--open-loop")) s.closed_loop = false;
  read(args, kSlaveSensor, s);
  read(args, kMaster, in.master);
  in.feature_length_m = args.number("--feature-m", in.feature_length_m, 0, 1);
  if (s.delta_max_m > s.deflection_limit_V * s.S_m_per_V * (1 + 1e-12))
    args.fail("--delta-max-m " + json::format_number(s.delta_max_m) + " exceeds the deflection limit * S = " +
              json::format_number(s.deflection_limit_V * s.S_m_per_V) + " m (Sec. 5.1.1)");
  return in;
}

}  // namespace telenano::app

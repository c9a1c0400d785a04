#include "app/cli/scaling_inputs.hpp"

#include "app/cli/params_cli.hpp"
#include <algorithm>

#include "haptics/devices/linear_motor.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

void declare_scaling_options(Args& args) {
  add_param_options(args);  // --preset / --params / --set: k_c, S, deflection limit and noise, stage resolution
  args.option("--H-m", "M", "initial tip height above the contact point H [m] (default 0.1e-6)")
      .option("--delta-max-m", "M", "largest indentation delta_max [m] (default 0.3e-6; at most deflection limit * S)")
      .option("--delta-p-m", "M", "stage positioning resolution delta_p [m] (default 10e-9)")
      .flag("--open-loop", "stage in open loop: the force resolution is the deflection noise only")
      .option("--k-c-N-per-m", "K", "cantilever stiffness k_c [N/m] (default 8)")
      .option("--S-m-per-V", "S", "deflection sensitivity S [m/V] (default 0.033e-6)")
      .option("--deflection-limit-V", "V", "deflection electronics saturation [V] (default 10)")
      .option("--noise-pp-V", "V", "peak-to-peak deflection noise e_c [V] (default 0.05)")
      .option("--f-s-min-N", "F", "slave force span, lower end [N] (default -0.6e-6)")
      .option("--f-s-max-N", "F", "slave force span, upper end [N] (default 2.6e-6)")
      .option("--master-range-m", "M", "master travel [m] (default 0.02)")
      .option("--master-delta-p-m", "M", "master position resolution [m] (default 40e-6)")
      .option("--master-f-max-N", "F", "master force range, upper end [N] (default 18)")
      .option("--master-f-min-N", "F", "master force range, lower end [N] (default -18)")
      .option("--master-delta-f-N", "F", "master force resolution [N] (default 0.1)")
      .option("--bandwidth-hz", "F", "master bandwidth f_m of Eq. 5.6 [Hz] (default: computed from Table 4.1, 1.318 Hz)")
      .option("--feature-m", "M", "feature length Delta_L of Eq. 5.6 [m] (default 10e-9)");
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
  haptics::MasterLimits& m = in.master;
  s.H_m = args.number("--H-m", s.H_m, 0, 1e-3);
  s.delta_max_m = args.number("--delta-max-m", s.delta_max_m, 0, 1e-3);
  s.delta_p_m = args.number("--delta-p-m", s.delta_p_m, 1e-12, 1e-3);
  if (args.has("--open-loop")) s.closed_loop = false;
  s.k_c_N_per_m = args.number("--k-c-N-per-m", s.k_c_N_per_m, 1e-4, 1e4);
  s.S_m_per_V = args.number("--S-m-per-V", s.S_m_per_V, 1e-12, 1e-3);
  s.deflection_limit_V = args.number("--deflection-limit-V", s.deflection_limit_V, 1e-3, 1e3);
  s.noise_pp_V = args.number("--noise-pp-V", s.noise_pp_V, 1e-9, 1e3);
  s.f_s_min_N = args.number("--f-s-min-N", s.f_s_min_N, -1, 1);
  s.f_s_max_N = args.number("--f-s-max-N", s.f_s_max_N, -1, 1);
  m.range_m = args.number("--master-range-m", m.range_m, 1e-6, 10);
  m.delta_p_m = args.number("--master-delta-p-m", m.delta_p_m, 1e-12, 1);
  m.f_max_N = args.number("--master-f-max-N", m.f_max_N, -1e4, 1e4);
  m.f_min_N = args.number("--master-f-min-N", m.f_min_N, -1e4, 1e4);
  m.delta_f_N = args.number("--master-delta-f-N", m.delta_f_N, 1e-9, 1e3);
  m.bandwidth_Hz = args.number("--bandwidth-hz", m.bandwidth_Hz, 0, 1e6);
  in.feature_length_m = args.number("--feature-m", in.feature_length_m, 0, 1);
  if (s.delta_max_m > s.deflection_limit_V * s.S_m_per_V * (1 + 1e-12))
    args.fail("--delta-max-m " + json::format_number(s.delta_max_m) + " exceeds the deflection limit * S = " +
              json::format_number(s.deflection_limit_V * s.S_m_per_V) + " m (Sec. 5.1.1)");
  return in;
}

}  // namespace telenano::app

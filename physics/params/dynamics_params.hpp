// The cantilever, deflection electronics and stage of a parameter set
// (physics/params/params.hpp) as the dynamics modules take them.
#pragma once

#include "physics/params/params.hpp"
#include "physics/probe/cantilever.hpp"
#include "physics/probe/deflection_electronics.hpp"
#include "physics/probe/force_curve.hpp"
#include "physics/stage/piezo_stage.hpp"

namespace telenano::physics {

CantileverMode cantilever_mode(const Params& p);
CantileverGeometry cantilever_geometry(const Params& p);
// Eq. 3.2 with the calibrated S of the set: the bridge sensitivity is
// 1/(S G1 G2), so that reading back with S returns the deflection.
DeflectionElectronicsParams deflection_electronics(const Params& p);
// Per-axis resonances, Q, the sensor, noise and the open-loop
// nonlinearities; the integral gains from the settling times,
// K_i = 4 / t_s (the 2 % settling of the PI + notch loop, measured:
// 160 1/s gives 25.0 ms at 250 Hz, 200 1/s 20.0 ms at 400 Hz).
PiezoStageConfig piezo_stage_config(const Params& p, std::uint64_t seed = 1);
// Speed, start gap, maximum load and step of the force_curve group.
ForceCurveOptions force_curve_options(const Params& p, ForceCurveMode mode);

}  // namespace telenano::physics

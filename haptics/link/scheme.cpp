#include "haptics/link/scheme.hpp"

#include "haptics/link/model_mediated.hpp"
#include "haptics/link/tdpa.hpp"
#include "haptics/link/wave.hpp"
#include "physics/core/error.hpp"

namespace telenano::link {

haptics::SlaveSample MasterHalf::sample_with_force(double force_N) const noexcept {
  haptics::SlaveSample s;
  s.z_m = last_.z_m;
  s.x_m = last_.x_m, s.y_m = last_.y_m;
  s.force_N = force_N;
  s.deflection_V = k_c_ > 0 && S_m_per_V_ > 0 ? force_N / (k_c_ * S_m_per_V_) : last_.deflection_V;
  s.deflection_saturated = (last_.flags & kSlaveFlagSaturated) != 0;
  return s;
}

haptics::SlaveTruth MasterHalf::truth() const noexcept {
  haptics::SlaveTruth t;
  t.gap_m = last_.gap_m;
  t.force_N = last_.force_N;
  t.surface_height_m = last_.surface_height_m;
  t.contact = (last_.flags & kSlaveFlagContact) != 0;
  t.tip_x_m = last_.tip_x_m;
  t.tip_y_m = last_.tip_y_m;
  t.stage_z_m = last_.stage_z_m;
  return t;
}

namespace {

// none: the controller's signals as they are, the link's delay in the loop.
class NoneMaster final : public MasterHalf {
 public:
  using MasterHalf::MasterHalf;
  void step(double z_command_m, double, MasterStream& out) noexcept override { out.z_command_m = z_command_m; }
  haptics::SlaveSample rendered() const noexcept override { return sample_with_force(last_.force_N); }
};

class NoneSlave final : public SlaveHalf {
 public:
  void begin(const haptics::SlaveSample& s) noexcept override { z_m_ = s.z_m; }
  void receive(const MasterStream& m) noexcept override { z_m_ = m.z_command_m; }
  double step(const haptics::SlaveSample&, double, SlaveStream&) noexcept override { return z_m_; }

 private:
  double z_m_ = 0;  // the newest command; held while none arrives
};

}  // namespace

std::unique_ptr<MasterHalf> make_master_half(const SchemeParams& params, const haptics::SlaveSpecs& slave,
                                             const LocalModel* model) {
  switch (params.scheme) {
    case Scheme::none: return std::make_unique<NoneMaster>(slave);
    case Scheme::wave: return std::make_unique<WaveMaster>(params, slave);
    case Scheme::tdpa: return std::make_unique<TdpaMaster>(slave);
    case Scheme::model_mediated:
      if (!model) throw InputError("model-mediated: the master needs its local model (a parameter set)");
      return std::make_unique<ModelMediatedMaster>(params, slave, *model);
  }
  throw InputError("unknown scheme");
}

std::unique_ptr<SlaveHalf> make_slave_half(const SchemeParams& params, const haptics::SlaveSpecs& specs,
                                           double force_limit_N) {
  switch (params.scheme) {
    case Scheme::none: return std::make_unique<NoneSlave>();
    case Scheme::wave: return std::make_unique<WaveSlave>(params);
    case Scheme::tdpa: return std::make_unique<TdpaSlave>();
    case Scheme::model_mediated: return std::make_unique<ModelMediatedSlave>(estimator_config(specs, force_limit_N));
  }
  throw InputError("unknown scheme");
}

}  // namespace telenano::link

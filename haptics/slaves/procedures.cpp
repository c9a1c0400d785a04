#include "haptics/slaves/procedures.hpp"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

namespace {

std::string fmt(double x) { return json::format_number(x); }

void check_fault(const SlaveDevice& slave, const SlaveSample& s, const char* during) {
  if (!s.fault) return;
  const SlaveStatus st = slave.status();
  throw InputError(std::string(during) + ": the slave faulted (" + st.fault_message + ") and retreated");
}

}  // namespace

ProcedureClock::ProcedureClock(SlaveDevice& slave, double tick_s)
    : slave_(slave), tick_s_(tick_s), real_time_(!slave.specs().simulated), start_(std::chrono::steady_clock::now()) {}

void ProcedureClock::tick() {
  if (stop_ && stop_->load()) throw InputError("interrupted (the slave was left safe)");
  slave_.advance(t_s_, tick_s_);
  t_s_ += tick_s_;
  if (real_time_) std::this_thread::sleep_until(start_ + std::chrono::duration<double>(t_s_));
}

void ProcedureClock::wait(double duration_s) {
  const auto ticks = static_cast<long long>(std::ceil(duration_s / tick_s_ - 1e-9));
  for (long long i = 0; i < ticks; ++i) tick();
}

void move_z(SlaveDevice& slave, ProcedureClock& clock, double z_m, double speed_m_per_s, double settle_s) {
  SlaveSample s = slave.measure();
  check_fault(slave, s, "move");
  double z = s.z_m;
  const double step = speed_m_per_s * clock.tick_s();
  for (int guard = 0; guard < 10000000 && std::abs(z_m - z) > 0; ++guard) {
    z += std::clamp(z_m - z, -step, step);
    slave.command_z(z);
    clock.tick();
  }
  slave.command_z(z_m);
  clock.wait(settle_s);
  check_fault(slave, slave.measure(), "move");
}

ApproachResult approach_surface(SlaveDevice& slave, ProcedureClock& clock, const ApproachConfig& a,
                                const SlaveSafetyLimits& limits, double gap_m, double preload_N) {
  ApproachResult r;
  const double t0 = clock.now_s();
  // The free baseline: the median of 20 readings.
  std::vector<double> free_V;
  SlaveSample s = slave.measure();
  check_fault(slave, s, "approach");
  const double z_start = s.z_m;
  for (int i = 0; i < 20; ++i) {
    clock.tick();
    s = slave.measure();
    check_fault(slave, s, "approach");
    free_V.push_back(s.deflection_V);
  }
  std::nth_element(free_V.begin(), free_V.begin() + 10, free_V.end());
  r.baseline_V = free_V[10];

  // Toward the sample until the deflection leaves the baseline.
  const double step = a.speed_m_per_s * clock.tick_s();
  double z = z_start;
  bool contact = false;
  while (z - z_start < a.max_travel_m) {
    z += step;
    slave.command_z(z);
    clock.tick();
    s = slave.measure();
    check_fault(slave, s, "approach");
    if (std::abs(s.deflection_V - r.baseline_V) > a.contact_threshold_V) {
      contact = true;
      break;
    }
  }
  r.travel_m = z - z_start;
  if (!contact)
    throw InputError("approach: no surface within " + fmt(a.max_travel_m) + " m (approach_max_travel_m) of z = " +
                     fmt(z_start) + " m: the deflection stayed within " + fmt(a.contact_threshold_V) + " V of " +
                     fmt(r.baseline_V) + " V");
  // Contact where the stage's sensor says it is (the reference leads it by the lag).
  r.contact_z_m = s.z_m;
  r.soft_limit_z_m = r.contact_z_m + limits.beyond_contact_m;
  slave.set_soft_limit(r.soft_limit_z_m);

  // Off the surface first (past any pull-off), then to where asked.
  move_z(slave, clock, r.contact_z_m - std::max(gap_m, 50e-9), 20 * a.speed_m_per_s, 0.05);
  if (preload_N > 0) {
    double zp = r.contact_z_m - std::max(gap_m, 50e-9);
    const double slow = 0.1 * a.speed_m_per_s * clock.tick_s();
    for (;;) {
      zp += slow;
      if (zp > r.soft_limit_z_m) throw InputError("approach: the preload was not reached before the soft limit");
      slave.command_z(zp);
      clock.tick();
      s = slave.measure();
      check_fault(slave, s, "approach");
      if (s.force_N >= preload_N) break;
    }
    clock.wait(0.05);
  }
  r.final_z_m = slave.measure().z_m;
  r.time_s = clock.now_s() - t0;
  return r;
}

}  // namespace telenano::haptics

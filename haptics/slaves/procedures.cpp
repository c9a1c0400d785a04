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
    : slave_(slave), tick_s_(tick_s), real_time_(!slave.specs().simulated), deadline_(std::chrono::steady_clock::now()) {}

void ProcedureClock::tick() {
  if (stop_ && stop_->load()) throw InputError("interrupted (the slave was left safe)");
  slave_.advance(t_s_, tick_s_);
  t_s_ += tick_s_;
  if (time_out_) time_out_->store(t_s_, std::memory_order_relaxed);
  if (!real_time_) return;
  // On schedule when ahead of it; when behind (a slow measurement), the
  // tick still lasts its length, so that a wait waits.
  const auto tick = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(tick_s_));
  deadline_ = std::max(deadline_ + tick, std::chrono::steady_clock::now() + tick);
  std::this_thread::sleep_until(deadline_);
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

  // Toward the sample until the deflection leaves the baseline: first fast
  // (ten times the speed; the deflection rises at most a few tenths of a
  // volt past the threshold before it is seen), then back off 0.2 um and
  // again at the speed, for the contact's position.
  const auto seek = [&](double z_from, double speed, double max_travel) {
    const double step = speed * clock.tick_s();
    double z = z_from;
    while (z - z_from < max_travel) {
      z += step;
      slave.command_z(z);
      clock.tick();
      s = slave.measure();
      check_fault(slave, s, "approach");
      if (std::abs(s.deflection_V - r.baseline_V) > a.contact_threshold_V) return true;
    }
    return false;
  };
  bool contact = seek(z_start, 10 * a.speed_m_per_s, a.max_travel_m);
  if (contact) {
    const double coarse_z = s.z_m;
    slave.set_soft_limit(coarse_z + limits.beyond_contact_m);
    move_z(slave, clock, coarse_z - 0.2e-6, 10 * a.speed_m_per_s, 0.05);
    contact = seek(slave.measure().z_m, a.speed_m_per_s, 0.6e-6);
  }
  r.travel_m = s.z_m - z_start;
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

RigPush push_on_rig(SlaveDevice& slave, ProcedureClock& clock, const ApproachConfig& approach,
                    const SlaveSafetyLimits& limits, double load_N, double distance_m, double speed_m_per_s) {
  RigPush p;
  p.approach = approach_surface(slave, clock, approach, limits, 0, load_N);
  const SlaveSample start = slave.measure();
  const double S = slave.specs().S_m_per_V;
  const double duration = distance_m / speed_m_per_s;
  const double t0 = clock.now_s();
  try {
    for (double t = 0; t < duration + 1e-12; t = clock.now_s() - t0) {
      slave.set_xy(start.x_m, start.y_m + speed_m_per_s * std::min(t, duration));
      clock.tick();
      const SlaveSample s = slave.measure();
      if (s.fault) {
        p.fault = slave.status().fault_message;
        break;
      }
      p.rows.push_back({clock.now_s() - t0, s.x_m, s.y_m, s.z_m, s.deflection_V, S * s.deflection_V, s.force_N});
    }
  } catch (const InputError& e) {
    p.fault = e.what();  // interrupted
  }
  return p;
}

}  // namespace telenano::haptics

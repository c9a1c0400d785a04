#include "haptics/link/link_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::link {

LinkEmulator::LinkEmulator(const EmulatorConfig& config, std::uint64_t direction)
    : config_(config),
      random_(config.seed * 0x9e3779b97f4a7c15ULL + direction + 1),
      slots_(std::make_unique<std::array<Slot, kCapacity>>()) {
  if (!(config.delay_s >= 0 && config.delay_s <= 2.0)) throw InputError("--link-delay-ms must be in [0, 2000]");
  if (!(config.jitter_s >= 0 && config.jitter_s <= config.delay_s + 1e-12))
    throw InputError("--link-jitter-ms must be in [0, the delay]");
  if (!(config.loss >= 0 && config.loss < 1)) throw InputError("--link-loss must be in [0, 1)");
  for (std::size_t i = 0; i < kCapacity; ++i) free_[i] = static_cast<std::uint16_t>(i);
}

bool LinkEmulator::submit(double now_s, const std::uint8_t* data, std::size_t size) noexcept {
  // Draw both numbers for every datagram, so that loss does not shift the jitter stream.
  const double u_loss = random_.uniform(), u_jitter = random_.uniform(-1.0, 1.0);
  if (u_loss < config_.loss) {
    ++lost_;
    return false;
  }
  if (count_ == kCapacity || size > kMaxDatagramBytes) {
    ++overflowed_;
    return false;
  }
  const std::uint16_t index = free_[kCapacity - 1 - count_];
  Slot& s = (*slots_)[index];
  s.due_s = now_s + std::max(0.0, config_.delay_s + config_.jitter_s * u_jitter);
  s.order = order_++;
  s.size = static_cast<std::uint16_t>(size);
  std::memcpy(s.bytes.data(), data, size);
  used_[count_++] = index;
  return true;
}

bool LinkEmulator::deliver(double now_s, std::uint8_t* out, std::size_t& size) noexcept {
  std::size_t best = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    const Slot& s = (*slots_)[used_[i]];
    if (s.due_s > now_s + 1e-12) continue;
    if (best == count_) {
      best = i;
      continue;
    }
    const Slot& b = (*slots_)[used_[best]];
    if (s.due_s < b.due_s || (s.due_s == b.due_s && s.order < b.order)) best = i;
  }
  if (best == count_) return false;
  const std::uint16_t index = used_[best];
  const Slot& s = (*slots_)[index];
  size = s.size;
  std::memcpy(out, s.bytes.data(), s.size);
  used_[best] = used_[--count_];
  free_[kCapacity - 1 - count_] = index;
  return true;
}

}  // namespace telenano::link

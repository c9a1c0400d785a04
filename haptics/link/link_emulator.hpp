// The link emulator (docs/network.md "Emulator"): one direction of a slow,
// lossy network, for tests and for training ("what does 200 ms feel
// like?"). Every datagram is lost with probability `loss`, else delivered
// `delay` +- `jitter` (uniform) after it was submitted, in the order of
// the delivery times (jitter can reorder). Seeded: the same seed and the
// same submissions give the same deliveries. Storage is fixed (kCapacity
// datagrams of up to kMaxDatagramBytes); a full emulator drops and counts.
// Nothing allocates after construction.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "haptics/link/link_types.hpp"
#include "haptics/link/wire.hpp"
#include "physics/core/seeded_random.hpp"

namespace telenano::link {

class LinkEmulator {
 public:
  static constexpr std::size_t kCapacity = 4096;  // 4 s of a 1 kHz stream

  // `direction` (0, 1) decorrelates the two directions' random streams.
  LinkEmulator(const EmulatorConfig& config, std::uint64_t direction);

  // Submit a datagram at time now_s. False when it is lost or the store is full.
  bool submit(double now_s, const std::uint8_t* data, std::size_t size) noexcept;
  // The earliest datagram due at now_s, if any: copied to out, size set.
  bool deliver(double now_s, std::uint8_t* out, std::size_t& size) noexcept;

  std::size_t pending() const noexcept { return count_; }
  std::uint64_t lost() const noexcept { return lost_; }
  std::uint64_t overflowed() const noexcept { return overflowed_; }
  const EmulatorConfig& config() const noexcept { return config_; }

 private:
  struct Slot {
    double due_s;
    std::uint64_t order;  // submission order: ties deliver first-in first-out
    std::uint16_t size;
    std::array<std::uint8_t, kMaxDatagramBytes> bytes;
  };
  EmulatorConfig config_;
  core::SeededRandom random_;
  std::unique_ptr<std::array<Slot, kCapacity>> slots_;
  std::array<std::uint16_t, kCapacity> used_{};  // indices of the occupied slots (first count_)
  std::array<std::uint16_t, kCapacity> free_{};  // indices of the free slots (first kCapacity - count_)
  std::size_t count_ = 0;
  std::uint64_t order_ = 0, lost_ = 0, overflowed_ = 0;
};

}  // namespace telenano::link

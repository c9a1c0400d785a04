// Lock-free single-writer / single-reader snapshot publishing (DESIGN.md,
// "Data flow"): the loop thread writes a whole T into its back slot and
// publishes it with one atomic exchange; the UI thread takes the newest
// published slot with another. Neither ever waits for the other, and a reader
// always sees a complete T (never one being written). T must be trivially
// copyable (a plain struct): writing it allocates nothing.
#pragma once

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace telenano::haptics {

template <class T>
class TripleBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "snapshots are plain structs");

 public:
  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // Writer: the slot to fill, then publish().
  T& back() noexcept { return slots_[back_]; }
  void publish() noexcept {
    // Hand the back slot over as "middle, fresh"; take the old middle as back.
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }
  void publish(const T& value) noexcept {
    back() = value;
    publish();
  }

  // Reader: true and `out` = the newest snapshot when one was published since
  // the last call; false (out untouched) otherwise.
  bool read(T& out) noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kFresh = 0x4, kIndex = 0x3;
  T slots_[3]{};
  std::uint8_t back_ = 0;                     // writer's slot
  std::atomic<std::uint8_t> middle_{1};       // exchanged slot (+ fresh bit)
  std::uint8_t front_ = 2;                    // reader's slot
};

}  // namespace telenano::haptics

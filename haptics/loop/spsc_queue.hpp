// A bounded single-producer / single-consumer queue: the UI thread sends
// commands to the loop, the loop sends log rows out (DESIGN.md, "Data flow").
// Storage is fixed at compile time; push and pop never allocate, block or
// throw. Capacity must be a power of two (one slot stays empty).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <type_traits>

namespace telenano::haptics {

template <class T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity: a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "queue items are plain structs");

 public:
  // Producer side. False when full (the item is dropped; the caller counts it).
  bool push(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) & (Capacity - 1);
    if (next == tail_.load(std::memory_order_acquire)) return false;
    items_[head] = item;
    head_.store(next, std::memory_order_release);
    return true;
  }
  // Consumer side. False when empty.
  bool pop(T& item) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    item = items_[tail];
    tail_.store((tail + 1) & (Capacity - 1), std::memory_order_release);
    return true;
  }
  bool empty() const noexcept { return tail_.load(std::memory_order_acquire) == head_.load(std::memory_order_acquire); }
  static constexpr std::size_t capacity() { return Capacity - 1; }

 private:
  std::array<T, Capacity> items_{};
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot the producer writes
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot the consumer reads
};

}  // namespace telenano::haptics

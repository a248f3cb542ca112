// SpscRing<T>: a bounded single-producer / single-consumer lock-free ring of trivially copyable
// values (frame-slot pointers), capacity fixed at construction (rounded up to a power of two).
// push() says "full" instead of growing; pop() says "empty". Only acquire/release atomics on
// the two indices (no fences), so ThreadSanitizer can check every use. We use it instead of
// moodycamel::ConcurrentQueue, whose atomic_thread_fence calls TSan cannot model (GCC refuses
// them under -fsanitize=thread with -Werror=tsan).
//   SpscRing<FrameSlot*> ring(64);   if (!ring.push(s)) ...;   FrameSlot* s; if (ring.pop(s)) ...
// Thread safety: exactly one thread calls push() and exactly one (other) thread calls pop();
// size() from anywhere (approximate).
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace curbside::service {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing holds plain values");

 public:
  explicit SpscRing(size_t min_capacity) {
    size_t cap = 2;
    while (cap < min_capacity) cap <<= 1;
    mask_ = cap - 1;
    items_ = std::make_unique<T[]>(cap);
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  size_t capacity() const noexcept { return mask_ + 1; }

  // Producer only. False when full.
  bool push(T value) noexcept {
    const size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ > mask_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ > mask_) return false;
    }
    items_[tail & mask_] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. False when empty.
  bool pop(T& out) noexcept {
    const size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = items_[head & mask_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  size_t size() const noexcept {
    const size_t tail = tail_.load(std::memory_order_acquire);
    const size_t head = head_.load(std::memory_order_acquire);
    return tail - head;
  }

 private:
  size_t mask_ = 0;
  std::unique_ptr<T[]> items_;
  alignas(64) std::atomic<size_t> head_{0};  // next to pop; written by the consumer
  size_t tail_cache_ = 0;                    // consumer's copy of tail_
  alignas(64) std::atomic<size_t> tail_{0};  // next to push; written by the producer
  size_t head_cache_ = 0;                    // producer's copy of head_
};

}  // namespace curbside::service

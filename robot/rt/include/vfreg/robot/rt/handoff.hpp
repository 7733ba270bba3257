#pragma once
// A one-slot hand-over of an owned object from a non-real-time thread to a real-time one, e.g.
// the next scan segment of an adaptive exploration (issue 29): the non-real-time side offers a
// heap object it built; the real-time side takes it by an atomic exchange when it is ready for
// it and retires the one it used before; the non-real-time side frees the retired one later
// (reclaim), never the real-time side. Neither side waits. One thread a side.

#include <atomic>
#include <memory>

namespace vfreg::robot::rt {

template <class T>
class Handoff {
 public:
  Handoff() = default;
  Handoff(const Handoff&) = delete;
  Handoff& operator=(const Handoff&) = delete;
  ~Handoff() {  // after both sides stopped
    delete pending_.load();
    delete retired_.load();
    delete active_;
  }

  // --- non-real-time side (frees; not RT-safe)
  // False (and `next` is freed) while an earlier offer is still waiting to be taken.
  bool offer(std::unique_ptr<T> next) {
    reclaim();
    T* expected = nullptr;
    if (!pending_.compare_exchange_strong(expected, next.get(), std::memory_order_acq_rel))
      return false;
    next.release();
    return true;
  }
  bool pending() const { return pending_.load(std::memory_order_acquire) != nullptr; }
  // Frees the object the real-time side retired, if any.
  void reclaim() { delete retired_.exchange(nullptr, std::memory_order_acq_rel); }

  // --- real-time side. RT-safe.
  // The offered object, now the active one (the previous active one retired), or null when none
  // is offered or the previous retiree is not reclaimed yet (it stays offered).
  T* take() {
    if (pending_.load(std::memory_order_acquire) == nullptr) return nullptr;
    if (retired_.load(std::memory_order_acquire) != nullptr) return nullptr;
    T* next = pending_.exchange(nullptr, std::memory_order_acq_rel);
    retired_.store(active_, std::memory_order_release);
    active_ = next;
    return next;
  }
  T* active() const { return active_; }  // the real-time side's only

 private:
  std::atomic<T*> pending_{nullptr}, retired_{nullptr};
  T* active_ = nullptr;
};

}  // namespace vfreg::robot::rt

#pragma once
// Lost and out-of-order datagrams from their sequence numbers (modulo 2³²), for any stream that
// numbers them (ATI RDT, the stage protocol). RT-safe.

#include <cstdint>

namespace vfreg::robot::net {

class SequenceTracker {
 public:
  // A number more than `restart_window` behind the newest is a peer that restarted (its
  // numbering began again), not a datagram that came late; within `restart_window` datagrams of
  // a restart, one more than the window ahead is a straggler of the old stream, dropped.
  explicit SequenceTracker(std::uint32_t restart_window = 1000) : window_(restart_window) {}
  // True when the datagram is newer than every one before it, or the first of a restarted
  // stream (use it); false: late, drop it.
  bool accept(std::uint32_t sequence);
  std::uint64_t lost() const { return lost_; }
  std::uint64_t reordered() const { return reordered_; }
  std::uint64_t restarts() const { return restarts_; }  // seen by a jump back past the window
  void restart() {  // a new stream: its numbering starts again
    started_ = false;
    restarted_ = true;
  }

 private:
  std::uint32_t window_;
  std::uint64_t restarts_ = 0;
  std::uint32_t since_restart_ = 0;  // datagrams taken since the numbering started again
  bool restarted_ = false;
  bool started_ = false;
  std::uint32_t last_ = 0;
  std::uint64_t lost_ = 0, reordered_ = 0;
};

}  // namespace vfreg::robot::net

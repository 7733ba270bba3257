#pragma once
// Lost and out-of-order datagrams from their sequence numbers (modulo 2³²), for any stream that
// numbers them (ATI RDT, the stage protocol). RT-safe.

#include <cstdint>

namespace vfreg::robot::net {

class SequenceTracker {
 public:
  // True when the datagram is newer than every one before it (use it); false: late, drop it.
  bool accept(std::uint32_t sequence);
  std::uint64_t lost() const { return lost_; }
  std::uint64_t reordered() const { return reordered_; }
  void restart() { started_ = false; }  // a new stream: its numbering starts again

 private:
  bool started_ = false;
  std::uint32_t last_ = 0;
  std::uint64_t lost_ = 0, reordered_ = 0;
};

}  // namespace vfreg::robot::net

#include "vfreg/robot/hw/net/sequence.hpp"

namespace vfreg::robot::net {

bool SequenceTracker::accept(std::uint32_t sequence) {
  if (!started_) {
    started_ = true;
    last_ = sequence;
    since_restart_ = restarted_ ? 0 : window_;  // a fresh tracker has no old stream behind it
    return true;
  }
  const auto ahead = static_cast<std::int32_t>(sequence - last_);  // modulo 2³²
  if (ahead > 0 && static_cast<std::uint32_t>(ahead) > window_ && since_restart_ < window_) {
    ++reordered_;  // a straggler of the stream before the restart: far ahead of the new one
    return false;
  }
  if (ahead > 0) {
    if (since_restart_ < window_) ++since_restart_;
    lost_ += static_cast<std::uint64_t>(ahead - 1);
    last_ = sequence;
    return true;
  }
  if (ahead < 0 && static_cast<std::uint32_t>(-static_cast<std::int64_t>(ahead)) > window_) {
    ++restarts_;  // the peer started again: its numbers count afresh from here
    last_ = sequence;
    since_restart_ = 0;
    return true;
  }
  ++reordered_;  // late or repeated: counted as lost when its successor came, so not lost after all
  if (ahead < 0 && lost_ > 0) --lost_;
  return false;
}

}  // namespace vfreg::robot::net

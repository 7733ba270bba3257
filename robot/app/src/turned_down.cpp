#include "turned_down.hpp"

#include <algorithm>

namespace vfreg::robot::app {

bool TurnedDown::contains(int version) const {
  // Version 0 (the a-priori model) is never below the floor: no watch or upload brings it.
  return versions_.count(version) > 0 || (version > 0 && version <= forgotten_);
}

void TurnedDown::remember(int version) {
  versions_.insert(version);
  while (versions_.size() > kRemembered) {
    forgotten_ = std::max(forgotten_, *versions_.begin());
    versions_.erase(versions_.begin());
  }
}

bool TurnedDown::refuse(int version) {
  if (contains(version)) return false;
  remember(version);
  return true;
}

bool TurnedDown::suspect(int version, const std::string& reason) {
  if (contains(version)) return false;
  remember(version);
  ++suspects_;
  listed_.push_back({version, cap_reason(reason, kReasonBytes)});
  if (listed_.size() > kListed) listed_.pop_front();
  return true;
}

std::string cap_reason(const std::string& reason, std::size_t max_bytes) {
  static const std::string more = "…";
  if (reason.size() <= max_bytes) return reason;
  if (max_bytes < more.size()) return {};
  std::size_t n = max_bytes - more.size();
  // reason[n] is the first byte dropped: a continuation byte (10xxxxxx) would split a character.
  while (n > 0 && (static_cast<unsigned char>(reason[n]) & 0xC0) == 0x80) --n;
  return reason.substr(0, n) + more;
}

}  // namespace vfreg::robot::app

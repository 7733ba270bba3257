#pragma once
// The fixture versions the server link would not render (refused or suspect, issue 33), in
// bounded memory: which were turned down, so that each is counted and logged once, and the latest
// suspect ones with their reasons, for the report. Versions come in rising order (the watch, the
// upload's new one) but for the start's short walk back, so the highest turned-down numbers are
// kept and any number at or below the highest one forgotten counts as turned down: never
// rendered, never counted twice. Not thread-safe: ServerLink holds its publish mutex.

#include <cstddef>
#include <deque>
#include <limits>
#include <set>
#include <string>

namespace vfreg::robot::app {

class TurnedDown {
 public:
  struct Suspect {
    int version = 0;
    std::string reason;  // at most kReasonBytes
  };
  static constexpr std::size_t kRemembered = 64;    // turned-down numbers kept for the lookups
  static constexpr std::size_t kListed = 64;        // suspect versions kept for the report
  static constexpr std::size_t kReasonBytes = 300;  // of a server's reason, "…" included

  bool contains(int version) const;
  // Each remembers the version; false (and nothing changes) when it was turned down already.
  bool refuse(int version);
  bool suspect(int version, const std::string& reason);

  const std::deque<Suspect>& listed() const { return listed_; }  // the latest, in the order seen
  int suspect_not_listed() const { return suspects_ - static_cast<int>(listed_.size()); }

 private:
  void remember(int version);

  std::set<int> versions_;                           // the highest kRemembered turned down
  int forgotten_ = std::numeric_limits<int>::min();  // the highest dropped from versions_
  std::deque<Suspect> listed_;
  int suspects_ = 0;
};

// `reason` cut to at most max_bytes, "…" included, at a UTF-8 character boundary.
std::string cap_reason(const std::string& reason, std::size_t max_bytes);

}  // namespace vfreg::robot::app

#pragma once
// What the dVRK arms share: a StreamerLink and the view of its latest feedback that one control
// cycle takes (update() once per read()). Ready, as the console decides it: ENABLED and homed,
// with fresh, valid data. Arms are enabled and homed from the console (state_command does not
// pass through the streamer), so vfreg only waits for it and says what it waits for.

#include <string>

#include "vfreg/robot/hw/dvrk/streamer_link.hpp"

namespace vfreg::robot::dvrk {

class StreamedArm {
 public:
  explicit StreamedArm(const StreamerLinkOptions& options) : link_(options) {}

  StreamerLink& link() { return link_; }
  const StreamerLink& link() const { return link_; }

  // RT-safe: takes the newest feedback.
  void update() { fb_ = link_.feedback(); }
  const ArmFeedback& arm() const { return fb_.arm; }
  const StampedFeedback& stamped() const { return fb_; }
  // Whether a datagram stamped `ns` (one of stamped()'s) came within stale_s. RT-safe.
  bool fresh(std::int64_t ns) const;
  // CRTK's state as the loops see it: enabled only when ENABLED and homed; a console that was
  // never heard from is disabled. RT-safe.
  OperatingState state() const;

  // Not RT, one thread (not the loops'): why the arm is not ready (empty when it is), e.g.
  // "PSM1: state DISABLED", from the link's monitoring copy, which goes to `seen` for the arm's
  // own checks.
  std::string not_ready_reason(StampedFeedback* seen);

 private:
  StreamerLink link_;
  StampedFeedback fb_;
};

}  // namespace vfreg::robot::dvrk

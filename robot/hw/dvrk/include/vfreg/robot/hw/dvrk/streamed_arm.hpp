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

  // RT-safe: takes the newest feedback; fresh() when a datagram came within stale_s.
  void update();
  const ArmFeedback& arm() const { return fb_.arm; }
  const StampedFeedback& stamped() const { return fb_; }
  bool fresh() const { return fresh_; }
  // Whether a datagram stamped `ns` (one of stamped()'s) came within stale_s. RT-safe.
  bool fresh(std::int64_t ns) const;
  // CRTK's state as the loops see it: enabled only when ENABLED and homed; a console that was
  // never heard from is disabled. RT-safe.
  OperatingState state() const;

  // Not RT: why the arm is not ready (empty when it is), e.g. "PSM1: state DISABLED".
  std::string not_ready_reason();

 private:
  StreamerLink link_;
  StampedFeedback fb_;
  bool fresh_ = false;
};

}  // namespace vfreg::robot::dvrk

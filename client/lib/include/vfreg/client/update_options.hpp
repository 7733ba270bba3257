#pragma once
// What an UpdateFixture call asks of the server, for both clients (Client, FixtureLink).

namespace vfreg::client {

struct UpdateFixtureOptions {
  // A batch of an exploration still under way (issue 29; the scan holds every contact so far):
  // a lighter update warm-started from the previous batch's version, marked provisional. A still
  // queued provisional update of the same model is superseded (ABORTED). false: the final update,
  // cold with the full options, the version that counts.
  bool provisional = false;
};

}  // namespace vfreg::client

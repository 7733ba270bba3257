#pragma once
// `--explore adaptive` (issue 29 items 1–3): instead of the raster over the whole region
// (Fig. 12a), short force-controlled scan segments chosen one at a time. A seed cross through the
// region's middle first; after every touch the contacts so far go to the server as a provisional
// batch (warm-started there), and the next touch is the one the planner (next_touch.hpp) predicts
// to lower the curve's error most per second, on that version's confidence and the contacts' pose
// information; ExploreStop ends it at the target predicted error, the time budget, or when no
// touch is worth making. Every touch runs through the same ScanController (force limit, governor,
// safe stop) and reaches the loops by RobotProcess::start_scan, so nothing in a cycle allocates.
// On the simulated clock loop time stands still while the server works, as in `full`: the run
// depends on its inputs only, and the server's seconds are reported apart.

#include "scenario_steps.hpp"

namespace vfreg::robot::app {

// Fills report["explore"]: the raster's figures where they apply, and seconds, contacts,
// path_mm, predicted_error_mm, stop_reason, touches and one row per provisional version.
void explore_adaptive(Scene& s);

}  // namespace vfreg::robot::app

#pragma once
// The fit check (api::FitCheck) as `vfreg register` and `vfreg fixture` print it, and --strict.

#include <nlohmann/json.hpp>
#include <string>

#include "cli_common.hpp"
#include "vfreg/api/fit_check.hpp"

namespace vfreg::cli {

// {"verdict", "residual_mm", "inlier_fraction", "roughness_mm", "runner_up": {"score_gap",
// "curve_shift_mm"} or null, "reason"}; a non-finite number is null.
nlohmann::json fit_check_json(const api::FitCheck& f);

// One line, newline included: `fit check: ok (residual 0.12 mm, 98 % inliers)`, or
// `fit check: suspect (runner-up 0.004 worse, moves the curve 6.1 mm): <reason>`. `moved` names
// what the runner-up's shift is of ("curve" for a fixture version, "model" for Register).
std::string fit_check_line(const api::FitCheck& f, const std::string& moved);

// --strict: kSuspect (after a line on stderr) where the check says suspect, else kOk.
ExitCode strict_code(bool strict, const api::FitCheck& f);

}  // namespace vfreg::cli

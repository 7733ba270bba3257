#include "fit_check_output.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

namespace vfreg::cli {
namespace {

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string format(const char* spec, double v) {
  char text[64];
  std::snprintf(text, sizeof text, spec, v);
  return text;
}

// The figures the verdict rests on, those that are known: the residual's and the inliers' always
// (a suspect verdict may rest on them alone; the reason says which), and a suspect's runner-up.
std::vector<std::string> figures(const api::FitCheck& f, const std::string& moved) {
  std::vector<std::string> out;
  if (std::isfinite(f.residual_mm)) out.push_back(format("residual %.2f mm", f.residual_mm));
  if (std::isfinite(f.inlier_fraction))
    out.push_back(format("%.0f %% inliers", 100.0 * f.inlier_fraction));
  const api::RunnerUp& r = f.runner_up;
  if (f.suspect() && r.exists()) {
    out.push_back("runner-up " + format("%.3f", std::abs(r.score_gap)) +
                  (r.score_gap < 0 ? " better" : " worse"));
    if (std::isfinite(r.curve_shift_mm))
      out.push_back("moves the " + moved + format(" %.1f mm", r.curve_shift_mm));
  }
  return out;
}

}  // namespace

nlohmann::json fit_check_json(const api::FitCheck& f) {
  nlohmann::json j = {{"verdict", api::to_string(f.verdict)},
                      {"residual_mm", finite_or_null(f.residual_mm)},
                      {"inlier_fraction", finite_or_null(f.inlier_fraction)},
                      {"roughness_mm", finite_or_null(f.roughness_mm)},
                      {"runner_up", nullptr},
                      {"reason", f.reason}};
  if (f.runner_up.exists())
    j["runner_up"] = {{"score_gap", finite_or_null(f.runner_up.score_gap)},
                      {"curve_shift_mm", finite_or_null(f.runner_up.curve_shift_mm)}};
  return j;
}

std::string fit_check_line(const api::FitCheck& f, const std::string& moved) {
  std::string line = std::string("fit check: ") + api::to_string(f.verdict);
  const std::vector<std::string> parts = figures(f, moved);
  for (std::size_t i = 0; i < parts.size(); ++i) line += (i == 0 ? " (" : ", ") + parts[i];
  if (!parts.empty()) line += ")";
  if (!f.reason.empty()) line += ": " + f.reason;
  return line + "\n";
}

ExitCode strict_code(bool strict, const api::FitCheck& f) {
  if (!strict || !f.suspect()) return kOk;
  std::cerr << "vfreg: --strict: the fit check says suspect"
            << (f.reason.empty() ? "" : ": " + f.reason) << "\n";
  return kSuspect;
}

}  // namespace vfreg::cli

#pragma once
// update_time's `provisional` table: the phantom's raster exploration sent in four batches (the
// first quarter of its lines, half, three quarters, all; each with its share of the outliers), each
// a provisional update (fixture/provisional.hpp) warm-started from the batch before, against a full
// update (cold, both fields) of the whole scan; interleaved per repetition, medians reported. For
// the whole scan also a cold provisional update and a warm one without the fit check, to tell the
// warm start's, the lighter options' and the check's shares apart.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/model.hpp"
#include "vfreg/fixture/provisional.hpp"
#include "vfreg/phantom/phantom.hpp"

namespace vfreg::perf {

struct Timed {
  std::vector<double> seconds;
  double eps_mm = 0.0;  // ε_o of the last run (eq. 5)
  int rigid = 0;        // the first rigid run's iterations, last run
  double median() const {
    std::vector<double> s = seconds;
    std::sort(s.begin(), s.end());
    return s[s.size() / 2];
  }
};

// One update, timed; `update` gets the options with a progress counter in them.
template <class Update>
fixture::FixtureVersion timed(const phantom::Phantom& ph, fixture::UpdateOptions o, Timed& t,
                              Update&& update) {
  int rigid = 0;
  o.dreg.progress = [&rigid](const registration::IterationInfo& i) {
    rigid += i.stage == "rigid";
    return true;
  };
  const auto t0 = std::chrono::steady_clock::now();
  fixture::FixtureVersion v = update(o);
  t.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  t.eps_mm = fixture::curve_error(v.curve, ph.curve_deformed).rms;
  t.rigid = rigid;
  return v;
}

inline int provisional_time(int reps) {
  const phantom::Phantom ph = phantom::make_phantom();
  const fixture::AprioriModel model = fixture::build_model(ph.model, ph.curve_model, nullptr, {});
  const double shares[] = {0.25, 0.5, 0.75, 1.0};
  std::vector<geometry::PointSet> batches;
  for (const double share : shares) batches.push_back(ph.exploration_share(share));
  std::vector<Timed> batch(4);
  Timed full, cold, unchecked;
  fixture::UpdateOptions no_check;
  no_check.fit_check.enabled = false;
  for (int r = 0; r < reps; ++r) {
    std::optional<fixture::WarmStart> warm, before_last;
    for (std::size_t b = 0; b < batches.size(); ++b) {
      if (b + 1 == batches.size()) before_last = warm;
      const fixture::FixtureVersion v = timed(ph, {}, batch[b], [&](const auto& o) {
        return fixture::update_provisional(model, batches[b], 1, o, warm);
      });
      warm = fixture::warm_start_of(v);
    }
    const geometry::PointSet& all = batches.back();
    timed(ph, {}, full, [&](const auto& o) { return fixture::update_fixture(model, all, 1, o); });
    timed(ph, {}, cold,
          [&](const auto& o) { return fixture::update_provisional(model, all, 1, o); });
    timed(ph, no_check, unchecked, [&](const auto& o) {
      return fixture::update_provisional(model, all, 1, o, before_last);
    });
  }
  std::printf("P_a %ld points; the exploration %ld points (%ld outliers); medians of %d\n\n",
              static_cast<long>(model.points.size()), static_cast<long>(ph.exploration.size()),
              static_cast<long>(ph.exploration.size() - ph.exploration_inliers), reps);
  std::printf(
      "| update | scan points | s | rigid iterations | eps_o mm | / full |\n"
      "| --- | --- | --- | --- | --- | --- |\n");
  auto row = [&](const std::string& what, Eigen::Index n, const Timed& t) {
    std::printf("| %s | %ld | %.3f | %d | %.3f | %.2f |\n", what.c_str(), static_cast<long>(n),
                t.median(), t.rigid, t.eps_mm, t.median() / full.median());
  };
  for (std::size_t b = 0; b < batches.size(); ++b)
    row(std::string("provisional, ") + (b ? "warm" : "cold") + ", " +
            std::to_string(static_cast<int>(100 * shares[b])) + " % of the lines",
        batches[b].size(), batch[b]);
  row("full, whole scan", batches.back().size(), full);
  row("provisional, cold, whole scan", batches.back().size(), cold);
  row("provisional, warm, whole scan, no fit check", batches.back().size(), unchecked);
  return 0;
}

}  // namespace vfreg::perf

#include "vfreg/wire/convert.hpp"

namespace vfreg::wire {

void to_proto(const api::IterationInfo& i, v1::Progress* m) {
  m->set_iteration(i.run > 0 ? i.run_iteration : i.iteration);
  m->set_sigma2(i.sigma2);
  m->set_objective(i.objective);
  m->set_change(i.change);
  m->set_run(i.run);
  m->set_stage(i.stage);
  m->set_call_iteration(i.iteration);
}

api::IterationInfo from_proto(const v1::Progress& m) {
  api::IterationInfo i;
  i.iteration = m.call_iteration() > 0 ? m.call_iteration() : m.iteration();  // older servers
  i.sigma2 = m.sigma2();
  i.objective = m.objective();
  i.change = m.change();
  i.stage = m.stage();
  i.run = m.run();
  i.run_iteration = m.run() > 0 ? m.iteration() : 0;
  return i;
}

void to_proto(const api::RegistrationStats& s, v1::RegistrationStats* m) {
  m->set_iterations(s.iterations);
  m->set_truncated_iterations(s.truncated_iterations);
  m->set_sigma2(s.sigma2);
  m->set_objective(s.objective);
  m->set_seconds_setup(s.seconds_setup);
  m->set_seconds_estep(s.seconds_estep);
  m->set_seconds_mstep(s.seconds_mstep);
  m->set_seconds_total(s.seconds_total);
  m->set_pairs(s.pairs);
  m->set_solver(s.solver);
  m->set_rank(s.rank);
  m->set_termination(api::to_string(s.termination));
  m->set_seconds_queued(s.seconds_queued);
}

api::RegistrationStats from_proto(const v1::RegistrationStats& m) {
  api::RegistrationStats s;
  s.iterations = m.iterations();
  s.truncated_iterations = m.truncated_iterations();
  s.sigma2 = m.sigma2();
  s.objective = m.objective();
  s.seconds_setup = m.seconds_setup();
  s.seconds_estep = m.seconds_estep();
  s.seconds_mstep = m.seconds_mstep();
  s.seconds_total = m.seconds_total();
  s.pairs = m.pairs();
  s.solver = m.solver();
  s.rank = m.rank();
  s.termination = api::parse_termination(m.termination());
  s.seconds_queued = m.seconds_queued();
  return s;
}

void to_proto(const geometry::Correspondences& c, v1::Correspondences* m) {
  m->mutable_index()->Add(c.index.data(), c.index.data() + c.index.size());
  m->mutable_posterior()->Add(c.posterior.data(), c.posterior.data() + c.posterior.size());
  m->mutable_reverse()->Add(c.reverse.data(), c.reverse.data() + c.reverse.size());
}

geometry::Correspondences from_proto(const v1::Correspondences& m, const std::string& field) {
  if (m.posterior_size() != m.index_size())
    throw WireError(field + ".posterior: " + std::to_string(m.posterior_size()) + " values for " +
                    std::to_string(m.index_size()) + " indices");
  geometry::Correspondences c;
  c.index = Eigen::Map<const Eigen::VectorXi>(m.index().data(), m.index_size());
  c.posterior = Eigen::Map<const Eigen::VectorXd>(m.posterior().data(), m.posterior_size());
  c.reverse = Eigen::Map<const Eigen::VectorXi>(m.reverse().data(), m.reverse_size());
  return c;
}

void to_proto(const api::ModelInfo& i, v1::ModelInfo* m) {
  m->set_name(i.name);
  m->set_versions(i.versions);
  m->set_points(i.points);
  m->set_curve_points(i.curve_points);
  m->set_curve_fit_rms_mm(i.curve_fit_rms);
}

api::ModelInfo from_proto(const v1::ModelInfo& m) {
  return {m.name(), m.versions(), static_cast<std::size_t>(m.points()),
          static_cast<std::size_t>(m.curve_points()), m.curve_fit_rms_mm()};
}

void to_proto(const api::FitCheck& f, v1::FitCheck* m) {
  switch (f.verdict) {
    case api::FitVerdict::unchecked:
      m->set_verdict(v1::FIT_UNCHECKED);
      break;
    case api::FitVerdict::ok:
      m->set_verdict(v1::FIT_OK);
      break;
    case api::FitVerdict::suspect:
      m->set_verdict(v1::FIT_SUSPECT);
      break;
  }
  m->set_residual_mm(f.residual_mm);
  m->set_inlier_fraction(f.inlier_fraction);
  m->set_roughness_mm(f.roughness_mm);
  if (f.runner_up.exists()) {
    m->mutable_runner_up()->set_score_gap(f.runner_up.score_gap);
    m->mutable_runner_up()->set_curve_shift_mm(f.runner_up.curve_shift_mm);
  }
  m->set_reason(f.reason);
}

api::FitCheck from_proto(const v1::FitCheck& m, const std::string& field) {
  api::FitCheck f;
  switch (m.verdict()) {
    case v1::FIT_UNCHECKED:
      return f;  // nothing else of it means anything
    case v1::FIT_OK:
      f.verdict = api::FitVerdict::ok;
      break;
    case v1::FIT_SUSPECT:
      f.verdict = api::FitVerdict::suspect;
      break;
    default:
      throw WireError(field + ".verdict: " + std::to_string(static_cast<int>(m.verdict())) +
                      " is no verdict this client knows");
  }
  f.residual_mm = m.residual_mm();
  f.inlier_fraction = m.inlier_fraction();
  f.roughness_mm = m.roughness_mm();
  if (m.has_runner_up()) f.runner_up = {m.runner_up().score_gap(), m.runner_up().curve_shift_mm()};
  f.reason = m.reason();
  return f;
}

}  // namespace vfreg::wire

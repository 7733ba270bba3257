#pragma once
// How much new contacts are predicted to reduce the VF curve's squared error (issue 29 item 2),
// the numerator of the next touch's score. A heuristic for ranking candidates, not a promise:
// the server's confidence (fixture/confidence.hpp) is what measures the error after the touch.
//
// Per curve sample i, with e_i = max(0, conf_i² − floor²) the error a touch could remove:
//   local  w_i = max over the new contacts k of exp(−d_ik² / 2r²): a contact at d_ik from the
//          sample takes that share of e_i (the data's reach: the confidence grows beyond it);
//   pose   ρ_i = max(0, 1 − s'_i² / s_i²), s_i the sample's sensitivity to the pose the contacts
//          so far pin weakly (geometry::PoseStability, Gelfand et al. 2003) and s'_i the same
//          with the new contacts, in the recorded contacts' frame (one prior for both, and
//          contacts only add information): normals that differ from the recorded ones (a slope, the
//          rim, the curve's far side) pin a flat patch's in-plane slide. pose_weight is the share
//          of e_i taken to be the pose's, and the pose acts on what the local term leaves:
//   gain_i = e_i·w_i + e_i·(1 − w_i)·pose_weight·ρ_i ≤ e_i.
// Already-good samples (conf_i ≤ floor) gain nothing. With no contacts yet the pose term is 0.
// Built and evaluated off the real-time threads (it allocates).

#include "vfreg/geometry/pose_stability.hpp"

namespace vfreg::robot {

struct TouchGainOptions {
  double influence_radius_m = 0.003;  // r: how far a contact lowers a sample's error
  double error_floor_m = 1e-4;        // no contact brings a sample under this (floor_mm)
  double pose_weight = 0.5;           // share of a sample's reducible error² taken as the pose's
  double pose_regularization = 1e-3;  // as the confidence's (ConfidenceOptions)
};

struct TouchGain {
  double local_m2 = 0.0;  // Σ e_i·w_i
  double pose_m2 = 0.0;   // Σ e_i·(1 − w_i)·pose_weight·ρ_i
  double total_m2() const { return local_m2 + pose_m2; }
};

class TouchGainModel {
 public:
  // The curve (m, task frame) and its per-sample estimated error (m); the contacts so far
  // (points m, unit normals). Throws std::invalid_argument for an empty curve, an error of the
  // wrong length, NaN/Inf or a negative error, contacts without normals, bad options.
  TouchGainModel(const geometry::Points& curve_m, const Eigen::VectorXd& curve_error_m,
                 const geometry::PointSet& contacts, const TouchGainOptions& options = {});

  // The gain of new contacts (points m, unit normals; not validated: the planner predicts them).
  TouchGain predict(const geometry::PointSet& new_contacts) const;

  // Σ e_i: the most any touch could gain.
  double reducible_m2() const { return reducible_.sum(); }

 private:
  geometry::Points curve_;
  Eigen::VectorXd reducible_;  // e_i
  geometry::PoseInformation recorded_;
  Eigen::VectorXd sensitivity2_;  // s_i²; empty without contacts
  geometry::PoseFrame frame_;     // the recorded contacts': s'_i is taken in it too
  TouchGainOptions o_;
};

}  // namespace vfreg::robot

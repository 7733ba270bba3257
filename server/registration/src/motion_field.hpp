#pragma once
// Internal: the nonrigid M-step solvers for (G + λσ²·d(P1)⁻¹)·W = d(P1)⁻¹·PX − Y (Myronenko &
// Song 2010, Fig. 4), each keeping what it can reuse across iterations.

#include <memory>

#include "vfreg/registration/estep.hpp"
#include "vfreg/registration/options.hpp"
#include "vfreg/registration/transform.hpp"

namespace vfreg::registration::detail {

class MotionField {
 public:
  virtual ~MotionField() = default;
  // Solves for W at this E-step (normalized Y, σ²) and updates displacement() = G·W.
  virtual void solve(const EStepResult& e, const Points& Y, double sigma2, double lambda) = 0;
  const Points& displacement() const { return GW_; }
  // tr(WᵀGW): the motion-field penalty of the objective is λ/2 of it.
  virtual double penalty() const = 0;
  // The learned field as kernel centres and coefficients (normalized frame).
  virtual NonrigidStage stage(const geometry::Normalization& n) const = 0;
  virtual const char* name() const = 0;
  virtual int rank() const { return 0; }

 protected:
  Points GW_;
};

// Right-hand side of the scaled system both Cholesky solvers factor: with D = d(P1), d = D^½ and
// W = D^½·V, (D^½·G·D^½ + λσ²·I)·V = D^-½·PX − D^½·Y. It is symmetric positive definite with
// eigenvalues ≥ λσ², and finite where P1 → 0 (PX_m ≤ P1_m·max|x|).
Eigen::MatrixXd scaled_rhs(const EStepResult& e, const Points& Y, const Eigen::VectorXd& d);

// Picks and builds the solver (the automatic choice by M); throws RegistrationError for a rank
// larger than M.
std::unique_ptr<MotionField> make_motion_field(const Points& Y, const NonrigidOptions& options);

std::unique_ptr<MotionField> make_dense(const Points& Y, const Kernel& kernel, Backend backend);
std::unique_ptr<MotionField> make_lowrank(const Points& Y, const Kernel& kernel,
                                          const NonrigidOptions& options);
std::unique_ptr<MotionField> make_sparse(const Points& Y, const Kernel& kernel, Backend backend);

}  // namespace vfreg::registration::detail

// Applies the fault model (eqs. 31–33) to a validated Problem, into reusable storage.
#pragma once

#include "ftalloc/problem.h"

namespace ftalloc {

class EffectiveProblemBuilder {
 public:
  // Fills `effective()` from `problem`, which must have passed ValidateProblem(). Allocates
  // only when the dimensions differ from the previous call.
  void Build(const Problem& problem);

  const EffectiveProblem& effective() const { return effective_; }
  // m×n: the generalized force per unit command each actuator really has under the fault
  // model, stuck actuators included, failed ones zero. τ_achieved = model_B() · u.
  const Eigen::MatrixXd& model_B() const { return model_B_; }
  // n: the command Allocator::allocate() writes for a removed actuator (stuck value, or 0
  // clamped into the bounds for a failed one); meaningful where !effective().free.
  const Eigen::VectorXd& removed_command() const { return removed_command_; }

 private:
  EffectiveProblem effective_;
  Eigen::MatrixXd model_B_;
  Eigen::VectorXd removed_command_;
};

}  // namespace ftalloc

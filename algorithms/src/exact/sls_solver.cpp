#include "sls_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "small_kernels.h"

namespace ftalloc {
namespace {

// Stage 1's penalty answer only sets τ* (made exact by the closest-attainable polish); stage 2
// minimises the effort itself.
BoxActiveSetOptions StageOneOptions(BoxActiveSetOptions options) {
  options.polish_effort = false;
  options.refine_free_commands = false;
  return options;
}

// Stage 2 is MIN-NORM, which never polishes (only WLS does) and factors by QR: no polish
// solver and no kept factors to hold.
BoxActiveSetOptions StageTwoOptions(BoxActiveSetOptions options) {
  options.polish_effort = false;
  options.factor_cache_entries = 0;
  return options;
}

}  // namespace

template <typename Scalar>
BasicSlsSolver<Scalar>::BasicSlsSolver(SlsOptions options)
    : options_(options),
      stage_one_(StageOneOptions(options.active_set)),
      stage_two_(StageTwoOptions(options.active_set)) {}

template <typename Scalar>
void BasicSlsSolver<Scalar>::Resize(int axes, int actuators) {
  stage_one_.Resize(axes, actuators);
  stage_two_.Resize(axes, actuators);
  polish_.Resize(axes, actuators);
  stage_one_inverse_demand_weight_.resize(axes);
  equality_.setZero(axes);
  target_.resize(axes);
  stage_two_target_.resize(axes);
  scaled_tau_.resize(axes);
  if (hair_.B.rows() != axes || hair_.B.cols() != actuators) hair_.unattainable = false;
  hair_.tau.resize(axes);
  hair_.B.resize(axes, actuators);
  hair_.lower.resize(actuators);
  hair_.upper.resize(actuators);
  stage_one_u_.resize(actuators);
  answer_one_u_.resize(actuators);
  answer_one_state_.resize(actuators);
  previous_two_.u.resize(actuators);
  stall_.from.resize(actuators);
  stall_.lower.resize(actuators);
  stall_.upper.resize(actuators);
  stall_.preferred.resize(actuators);
  stage_one_u_.setZero();
  stage_one_state_.setConstant(BoundState::kFree);
  stall_.target.resize(axes);
  previous_two_.state.resize(actuators);
  previous_two_.target.resize(axes);
  normalized_d_.resize(actuators);
  stage_one_d_.resize(actuators);
  face_lower_.resize(actuators);
  face_upper_.resize(actuators);
  normal_.resize(axes);
  lambda_.setZero(axes);
  gradient_.setZero(actuators);
  stage_one_state_.resize(actuators);
}

template <typename Scalar>
Status BasicSlsSolver<Scalar>::Solve(const Matrix& B, const Vector& demanded_tau, const Vector& lower,
                                     const Vector& upper, const Vector& preferred,
                                     const Vector& inverse_actuator_weight, const Vector& demand_weight,
                                     Scalar demanded_force_scale, Vector& u, StateVector& state, int* iterations,
                                     bool resume) {
  NormaliseInverseWeights(inverse_actuator_weight);
  const Scalar epsilon = SetStageOneWeights(B, lower, upper, demand_weight);
  const Scalar force_scale = AimWithinReach(B, demanded_tau, lower, upper, demanded_force_scale);
  const Scalar largest_weight = demand_weight.maxCoeff();
  const Scalar tolerance = options_.equality_tolerance * force_scale * largest_weight;
  const ScaledProblem problem{B,           scaled_tau_, lower,   upper,          preferred, normalized_d_,
                              demand_weight, force_scale, epsilon, largest_weight, tolerance};
  const Status status = SolveStageOne(problem, u, state, iterations);
  if (status != Status::kExact) return status;
  const bool attainable = ChooseStageTwoTarget(problem, u, state);
  stage_two_.set_max_iterations(options_.stage_two_max_iterations > 0 ? options_.stage_two_max_iterations
                                                                      : 2 * static_cast<int>(B.cols()) + 4);
  if (resume && StalledHereBefore(problem, u)) return Status::kExact;
  SolveStageTwoWithFallbacks(problem, attainable, resume, u, state, iterations);
  return Status::kExact;
}

template <typename Scalar>
void BasicSlsSolver<Scalar>::NormaliseInverseWeights(const Vector& d_in) {
  const Scalar largest_d = d_in.maxCoeff();
  multiplier_scale_ = largest_d > 0.0 ? largest_d : 1.0;
  Scalar smallest_d = largest_d;  // over the actuators that can move
  for (Eigen::Index j = 0; j < d_in.size(); ++j) {
    if (d_in[j] >= std::numeric_limits<Scalar>::min()) smallest_d = std::min(smallest_d, d_in[j]);
  }
  if (largest_d > 0.0 && smallest_d < largest_d * std::sqrt(std::numeric_limits<Scalar>::min())) {
    multiplier_scale_ = std::ldexp(Scalar(1), (std::ilogb(largest_d) + std::ilogb(smallest_d)) / 2);
  }
  normalized_d_ = d_in / multiplier_scale_;
}

template <typename Scalar>
Scalar BasicSlsSolver<Scalar>::SetStageOneWeights(const Matrix& B, const Vector& lower, const Vector& upper,
                                                  const Vector& demand_weight) {
  const Vector& d = normalized_d_;
  // D₁⁻¹ = diag(range²)/max over the actuators the weights let move: τ* does not depend on W.
  Scalar largest_range = 0.0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    stage_one_d_[j] = d[j] >= std::numeric_limits<Scalar>::min() ? upper[j] - lower[j] : 0.0;
    largest_range = std::max(largest_range, stage_one_d_[j]);
  }
  if (largest_range > 0.0) stage_one_d_ = (stage_one_d_ / largest_range).cwiseAbs2();
  // ε_i = regularization · max_k (B D₁⁻¹ Bᵀ)_kk · min(1, (B D₁⁻¹ Bᵀ)_ii / (kRowSpread · max));
  // a zero row takes the largest's.
  Scalar largest_diagonal = 0.0;  // max_i (B D₁⁻¹ Bᵀ)_ii
  for (Eigen::Index i = 0; i < B.rows(); ++i) {
    stage_one_inverse_demand_weight_[i] = B.row(i).cwiseAbs2().dot(stage_one_d_);
    largest_diagonal = std::max(largest_diagonal, stage_one_inverse_demand_weight_[i]);
  }
  if (!(largest_diagonal > 0.0)) largest_diagonal = 1.0;  // nothing can move: any ε will do
  const Scalar epsilon = options_.stage_one_regularization * largest_diagonal;  // max_i ε_i
  constexpr Scalar kRowSpread = 1e-4;  // diagonals within 1e-4 (rows within 1e-2) share ε
  for (Eigen::Index i = 0; i < B.rows(); ++i) {
    const Scalar diagonal = stage_one_inverse_demand_weight_[i];
    const Scalar share = diagonal > 0.0 ? std::min(Scalar(1), diagonal / (kRowSpread * largest_diagonal)) : Scalar(1);
    stage_one_inverse_demand_weight_[i] = epsilon * share / (demand_weight[i] * demand_weight[i]);
  }
  return epsilon;
}

template <typename Scalar>
Scalar BasicSlsSolver<Scalar>::AimWithinReach(const Matrix& B, const Vector& demanded_tau, const Vector& lower,
                                              const Vector& upper, Scalar demanded_force_scale) {
  // reach = Σ_j ‖b_j‖∞ max(|u̲_j|, |ū_j|); beyond kFarDemand × reach, τ* depends on τ's direction only.
  Scalar reach = 0.0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    reach += B.col(j).template lpNorm<Eigen::Infinity>() * std::max(std::abs(lower[j]), std::abs(upper[j]));
  }
  const Scalar demand_size = demanded_tau.template lpNorm<Eigen::Infinity>();
  const Scalar far = kFarDemand * (reach > 0.0 ? reach : 1.0);
  scaled_tau_ = demanded_tau;
  Scalar force_scale = demanded_force_scale;
  if (demand_size > far) {
    scaled_tau_ *= far / demand_size;
    force_scale = far + reach;
  }
  return force_scale;
}

template <typename Scalar>
Status BasicSlsSolver<Scalar>::SolveStageOne(const ScaledProblem& problem, Vector& u, StateVector& state,
                                             int* iterations) {
  int stage_one_iterations = 0;
  stage_two_used_ = false;
  face_pinned_ = 0;
  const Status status = stage_one_.Solve(problem.B, problem.tau, problem.lower, problem.upper, problem.preferred,
                                         stage_one_d_, stage_one_inverse_demand_weight_, u, state,
                                         &stage_one_iterations);
  *iterations = stage_one_iterations;
  stage_one_u_ = u;  // where a warm start resumes, whatever stage 1's status
  stage_one_state_ = state;
  answer_one_u_ = u;  // as stage 2 and the fallbacks use it: polished below when unattainable
  answer_one_state_ = state;
  // Stage 1's multipliers belong to D₁, not to the stated problem: none unless stage 2 answers.
  lambda_.setZero(problem.B.rows());
  gradient_.setZero(problem.B.cols());
  polished_ = false;
  return status;
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::ChooseStageTwoTarget(const ScaledProblem& problem, Vector& u, StateVector& state) {
  target_.noalias() = problem.B * u;
  const Scalar miss = (problem.demand_weight.array() * (target_ - problem.tau).array().abs()).maxCoeff();
  // Attainability depends on B, τ and the box only: a τ found unattainable by a hair stays so.
  const bool known_unattainable = hair_.unattainable && internal::SameBytes(hair_.tau, problem.tau) &&
                                  internal::SameBytes(hair_.B, problem.B) &&
                                  internal::SameBytes(hair_.lower, problem.lower) &&
                                  internal::SameBytes(hair_.upper, problem.upper);
  bool attainable =
      !known_unattainable && miss <= options_.attainable_tolerance * problem.force_scale * problem.largest_weight;
  if (!attainable && PolishStageOne(problem)) {
    u = answer_one_u_;
    state = answer_one_state_;
    target_.noalias() = problem.B * u;
    attainable = polish_.rank() == problem.B.rows();  // the free columns span every axis: τ* = τ
  }
  hair_.unattainable = false;
  if (attainable) target_ = problem.tau;
  return attainable;
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::StalledHereBefore(const ScaledProblem& problem, const Vector& u) const {
  return stall_.stalled && (stall_.from.array() == u.array()).all() &&
         (stall_.target.array() == target_.array()).all() && (stall_.lower.array() == problem.lower.array()).all() &&
         (stall_.upper.array() == problem.upper.array()).all() &&
         (stall_.preferred.array() == problem.preferred.array()).all();
}

template <typename Scalar>
void BasicSlsSolver<Scalar>::SolveStageTwoWithFallbacks(const ScaledProblem& problem, bool attainable, bool resume,
                                                        Vector& u, StateVector& state, int* iterations) {
  stage_two_target_ = target_;
  // Last cycle's very τ*, where the face reduction misjudged the face: the plain stage 2 at once.
  const bool same_target =
      resume && previous_two_.valid && internal::SameBytes(previous_two_.target, stage_two_target_);
  const bool face_known_misjudged = same_target && previous_two_.face_misjudged;
  face_pinned_ = attainable || face_known_misjudged ? 0 : PinFace(problem);
  bool face_misjudged = face_known_misjudged;
  const Vector& two_lower = face_pinned_ > 0 ? face_lower_ : problem.lower;
  const Vector& two_upper = face_pinned_ > 0 ? face_upper_ : problem.upper;
  const bool from_previous = resume && ResumeStageTwo(problem, two_lower, two_upper, same_target, u, state);
  bool solved = SolveStageTwo(problem, two_lower, two_upper, u, state, iterations);
  if (!solved && from_previous) {  // the previous answer misled it: from stage 1's point, as cold
    u = answer_one_u_;
    state = answer_one_state_;
    solved = SolveStageTwo(problem, two_lower, two_upper, u, state, iterations);
  }
  if (!solved && attainable) solved = SolveStageTwoOnAHairMiss(problem, u, state, iterations);
  if (solved && face_pinned_ > 0) CompleteFaceMultipliers(problem, u, state);
  if (!solved && face_pinned_ > 0) {  // the reduction misjudged the face: the plain stage 2
    face_misjudged = true;
    face_pinned_ = 0;
    u = answer_one_u_;
    state = answer_one_state_;
    solved = SolveStageTwo(problem, problem.lower, problem.upper, u, state, iterations);
  }
  if (solved) {
    RememberStageTwo(u, state, face_misjudged);
  } else {
    KeepStageOneAnswer(problem, u, state);
  }
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::ResumeStageTwo(const ScaledProblem& problem, const Vector& lower, const Vector& upper,
                                            bool same_target, Vector& u, StateVector& state) {
  if (!previous_two_.valid || previous_two_.u.size() != u.size()) return false;
  // Feasible: inside the box and Bu = τ* to the rounding of its terms (or τ* unchanged).
  bool inside = true;
  Scalar terms = stage_two_target_.template lpNorm<Eigen::Infinity>();
  for (Eigen::Index j = 0; j < u.size() && inside; ++j) {
    inside = previous_two_.u[j] >= lower[j] && previous_two_.u[j] <= upper[j];
    terms += problem.B.col(j).template lpNorm<Eigen::Infinity>() * std::abs(previous_two_.u[j]);
  }
  target_.noalias() = problem.B * previous_two_.u;
  const Scalar previous_miss =
      (problem.demand_weight.array() * (target_ - stage_two_target_).array().abs()).maxCoeff();
  const Scalar rounding =
      static_cast<Scalar>(options_.active_set.inconsistency_tolerance) * terms * problem.largest_weight;
  if (!(inside && previous_miss <= problem.tolerance && (same_target || previous_miss <= rounding))) return false;
  u = previous_two_.u;
  state = previous_two_.state;
  // An actuator the last face reduction pinned and this one does not resumes held at its bound.
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (state[j] != BoundState::kPinned || lower[j] == upper[j]) continue;
    if (u[j] == lower[j]) state[j] = BoundState::kAtLower;
    if (u[j] == upper[j]) state[j] = BoundState::kAtUpper;
  }
  // Unchanged τ*: the active set's anti-cycling memory resumes too.
  if (same_target) stage_two_.ResumeReleased(previous_two_.released, previous_two_.released_from_upper, previous_two_.cycled);
  return true;
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::SolveStageTwo(const ScaledProblem& problem, const Vector& lower, const Vector& upper,
                                           Vector& u, StateVector& state, int* iterations) {
  int stage_two_iterations = 0;
  const Status status = stage_two_.Solve(problem.B, stage_two_target_, lower, upper, problem.preferred, problem.d,
                                         equality_, u, state, &stage_two_iterations);
  *iterations += stage_two_iterations;
  if (status != Status::kExact) return false;
  // It counts only if it met τ*: on an inconsistent system its point is neither MIN-NORM nor SLS.
  target_.noalias() = problem.B * u;
  if ((problem.demand_weight.array() * (target_ - stage_two_target_).array().abs()).maxCoeff() > problem.tolerance) {
    return false;
  }
  lambda_ = stage_two_.demand_multiplier();
  gradient_ = stage_two_.bound_multiplier();
  return true;
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::SolveStageTwoOnAHairMiss(const ScaledProblem& problem, Vector& u, StateVector& state,
                                                      int* iterations) {
  if (!polished_) PolishStageOne(problem);
  stage_two_target_.noalias() = problem.B * answer_one_u_;
  hair_.unattainable = true;
  hair_.tau = problem.tau;
  hair_.B = problem.B;
  hair_.lower = problem.lower;
  hair_.upper = problem.upper;
  face_pinned_ = PinFace(problem);
  u = answer_one_u_;
  state = answer_one_state_;
  return SolveStageTwo(problem, face_pinned_ > 0 ? face_lower_ : problem.lower,
                       face_pinned_ > 0 ? face_upper_ : problem.upper, u, state, iterations);
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::PolishStageOne(const ScaledProblem& problem) {
  polished_ = polish_.Polish(problem.B, problem.tau, problem.lower, problem.upper, stage_one_d_,
                             problem.demand_weight, answer_one_state_, options_.active_set.equality_rank_tolerance,
                             options_.face_cosine, options_.active_set.bound_tolerance, answer_one_u_);
  return polished_;
}

template <typename Scalar>
int BasicSlsSolver<Scalar>::PinFace(const ScaledProblem& problem) {
  const Matrix& B = problem.B;
  const Vector& lower = problem.lower;
  const Vector& upper = problem.upper;
  const Vector& d = stage_one_d_;
  face_lower_ = lower;
  face_upper_ = upper;
  // ν = W_v²(τ − Bu₁); the face is judged by b_jᵀν, never by stage 1's working set alone.
  normal_ = problem.tau;
  normal_.noalias() -= B * answer_one_u_;
  normal_.array() *= problem.demand_weight.array().square();
  const Scalar normal_size = normal_.norm();
  int pinned = 0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    const BoundState held = answer_one_state_[j];
    if (held != BoundState::kAtLower && held != BoundState::kAtUpper) continue;
    // b_jᵀν > 0: the demand pushes u_j up. The effort term is ∞ or NaN when d_j = 0: never pinned.
    const Scalar along = B.col(j).dot(normal_);
    const Scalar outward = held == BoundState::kAtUpper ? along : -along;
    const Scalar effort = (std::abs(answer_one_u_[j] - problem.preferred[j]) + (upper[j] - lower[j])) / d[j];
    const Scalar threshold = std::max(options_.face_cosine * B.col(j).norm() * normal_size,
                                      options_.face_dominance * problem.epsilon * effort);
    if (!(outward > threshold)) continue;
    const Scalar bound = held == BoundState::kAtUpper ? upper[j] : lower[j];
    face_lower_[j] = face_upper_[j] = bound;
    ++pinned;
  }
  return pinned;
}

template <typename Scalar>
void BasicSlsSolver<Scalar>::CompleteFaceMultipliers(const ScaledProblem& problem, const Vector& u,
                                                     const StateVector& state) {
  const Matrix& B = problem.B;
  const Vector& d = problem.d;
  // ν = W_v²(τ − Bu), cleaned of rounding along the face (the free columns' span), so that
  // adding αν to λ leaves the free actuators' stationarity untouched.
  normal_ = problem.tau;
  normal_.noalias() -= B * u;
  normal_.array() *= problem.demand_weight.array().square();
  stage_two_.RemoveFreeRange(normal_);
  // The smallest α ≥ 0 with g_j = D_j(u_j − u_p,j) − b_jᵀ(λ + αν) ≤ 0 at ū (b_jᵀν > 0) and
  // ≥ 0 at u̲ (b_jᵀν < 0) for every actuator pinned to the face.
  Scalar alpha = 0.0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    const bool face = face_lower_[j] == face_upper_[j] && problem.lower[j] != problem.upper[j];
    if (!face) continue;
    const Scalar along = B.col(j).dot(normal_);
    const bool outward = face_upper_[j] == problem.upper[j] ? along > 0.0 : along < 0.0;
    if (!outward) continue;
    const Scalar need = ((u[j] - problem.preferred[j]) / d[j] - B.col(j).dot(lambda_)) / along;
    if (std::isfinite(need)) alpha = std::max(alpha, need);
  }
  lambda_ += alpha * normal_;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] == BoundState::kFree) {
      gradient_[j] = 0.0;
      continue;
    }
    const Scalar pull = B.col(j).dot(lambda_);
    const Scalar offset = u[j] - problem.preferred[j];
    gradient_[j] = d[j] >= std::numeric_limits<Scalar>::min()
                       ? offset / d[j] - pull
                       : (offset == 0.0 ? -pull : std::copysign(std::numeric_limits<Scalar>::infinity(), offset));
  }
}

template <typename Scalar>
void BasicSlsSolver<Scalar>::KeepStageOneAnswer(const ScaledProblem& problem, Vector& u, StateVector& state) {
  u = answer_one_u_;
  state = answer_one_state_;
  lambda_.setZero(problem.B.rows());
  gradient_.setZero(problem.B.cols());
  stage_two_used_ = false;
  previous_two_.valid = false;
  stall_.stalled = true;
  stall_.from = u;
  stall_.target = stage_two_target_;
  stall_.lower = problem.lower;
  stall_.upper = problem.upper;
  stall_.preferred = problem.preferred;
}

template <typename Scalar>
void BasicSlsSolver<Scalar>::RememberStageTwo(const Vector& u, const StateVector& state, bool face_misjudged) {
  stage_two_used_ = true;
  stall_.stalled = false;
  previous_two_.u = u;
  previous_two_.state = state;
  previous_two_.target = stage_two_target_;
  previous_two_.released = stage_two_.last_released();
  previous_two_.cycled = stage_two_.last_cycled();
  previous_two_.released_from_upper = stage_two_.last_released_from_upper();
  previous_two_.valid = true;
  previous_two_.face_misjudged = face_misjudged;
}

template class BasicSlsSolver<double>;
template class BasicSlsSolver<float>;

}  // namespace ftalloc

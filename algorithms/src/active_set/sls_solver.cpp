#include "ftalloc/sls_solver.h"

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

}  // namespace

template <typename Scalar>
BasicSlsSolver<Scalar>::BasicSlsSolver(SlsOptions options)
    : options_(options), stage_one_(StageOneOptions(options.active_set)), stage_two_(options.active_set) {}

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
  if (hair_B_.rows() != axes || hair_B_.cols() != actuators) hair_unattainable_ = false;
  hair_tau_.resize(axes);
  hair_B_.resize(axes, actuators);
  hair_lower_.resize(actuators);
  hair_upper_.resize(actuators);
  stage_one_u_.resize(actuators);
  answer_one_u_.resize(actuators);
  answer_one_state_.resize(actuators);
  previous_two_u_.resize(actuators);
  stalled_from_.resize(actuators);
  stalled_lower_.resize(actuators);
  stalled_upper_.resize(actuators);
  stalled_preferred_.resize(actuators);
  stage_one_u_.setZero();
  stage_one_state_.setConstant(BoundState::kFree);
  stalled_target_.resize(axes);
  previous_two_state_.resize(actuators);
  previous_two_target_.resize(axes);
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
                        const Vector& upper, const Vector& preferred, const Vector& d_in,
                        const Vector& demand_weight, Scalar demanded_force_scale, Vector& u,
                        Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int* iterations, bool resume) {
  const Eigen::Index m = B.rows();
  // MIN-NORM's minimiser is unchanged by D → D·s, so d is normalised by its largest entry (S clear
  // of subnormals when every d is tiny), or, where the mobile d span more than 1/√DBL_MIN, by the
  // geometric mean of the extremes (a power of 2), so that d spans 1/√spread…√spread and λ ~
  // Δu/(d|b|) stays finite. The multipliers are then s times the stated problem's.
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
  const Vector& d = normalized_d_;
  // Stage 1 only has to find τ*, which does not depend on W_u: it runs on D₁⁻¹ = diag(range²)
  // (normalised) over the actuators the weights let move, so that neither the weights' dynamic
  // range (fault weights span 1e-301..1) nor the command units decide which actuators reach
  // τ*; the weights enter in stage 2, on the face.
  Scalar largest_range = 0.0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    stage_one_d_[j] = d[j] >= std::numeric_limits<Scalar>::min() ? upper[j] - lower[j] : 0.0;
    largest_range = std::max(largest_range, stage_one_d_[j]);
  }
  if (largest_range > 0.0) stage_one_d_ = (stage_one_d_ / largest_range).cwiseAbs2();
  // ε_i = regularization · max_k (B D₁⁻¹ Bᵀ)_kk · min(1, (B D₁⁻¹ Bᵀ)_ii / (kRowSpread · max)):
  // a row more than kRowSpread below the largest follows its own diagonal (ε_i/diag_i =
  // regularization/kRowSpread), so a row 1e12 times the rest does not drown the others. A zero
  // row takes the largest's.
  Scalar largest_diagonal = 0.0;  // max_i (B D₁⁻¹ Bᵀ)_ii
  for (Eigen::Index i = 0; i < m; ++i) {
    stage_one_inverse_demand_weight_[i] = B.row(i).cwiseAbs2().dot(stage_one_d_);
    largest_diagonal = std::max(largest_diagonal, stage_one_inverse_demand_weight_[i]);
  }
  if (!(largest_diagonal > 0.0)) largest_diagonal = 1.0;  // nothing can move: any ε will do
  const Scalar epsilon = options_.stage_one_regularization * largest_diagonal;  // max_i ε_i (PinFace)
  constexpr Scalar kRowSpread = 1e-4;  // diagonals within 1e-4 (rows within 1e-2) share ε
  for (Eigen::Index i = 0; i < m; ++i) {
    const Scalar diagonal = stage_one_inverse_demand_weight_[i];
    const Scalar share = diagonal > 0.0 ? std::min(Scalar(1), diagonal / (kRowSpread * largest_diagonal)) : Scalar(1);
    stage_one_inverse_demand_weight_[i] = epsilon * share / (demand_weight[i] * demand_weight[i]);
  }
  // A demand beyond kFarDemand × what the box can produce (reach) is unattainable by a margin
  // no double resolves (float: kFarDemand = 1e12): its closest attainable τ* depends only on where it points, to within
  // reach²/‖τ‖. The stages aim at it scaled down to that size, so that λ = Γ(τ − Bu) of stage 1
  // (Γ ~ 1/ε) cannot overflow (τ = −1e300 did); τ* is unchanged below rounding.
  Scalar reach = 0.0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    reach += B.col(j).template lpNorm<Eigen::Infinity>() * std::max(std::abs(lower[j]), std::abs(upper[j]));
  }
  const Scalar demand_size = demanded_tau.template lpNorm<Eigen::Infinity>();
  const Scalar far = kFarDemand * (reach > 0.0 ? reach : 1.0);
  scaled_tau_ = demanded_tau;
  Scalar force_scale = demanded_force_scale;  // ‖τ‖∞ + reach: the stages' tolerances follow τ
  if (demand_size > far) {
    scaled_tau_ *= far / demand_size;
    force_scale = far + reach;
  }
  const Vector& tau = scaled_tau_;
  int stage_one_iterations = 0;
  stage_two_used_ = false;
  face_pinned_ = 0;
  Status status = stage_one_.Solve(B, tau, lower, upper, preferred, stage_one_d_, stage_one_inverse_demand_weight_, u,
                                   state, &stage_one_iterations);
  *iterations = stage_one_iterations;
  stage_one_u_ = u;  // where a warm start resumes, whatever stage 1's status
  stage_one_state_ = state;
  // Stage 1's answer as stage 2 and the fallbacks use it: the penalty's, or polished below. (A
  // warm start resumes from the penalty's own answer, where the penalty stage stops at once.)
  answer_one_u_ = u;
  answer_one_state_ = state;
  // Stage 1's multipliers belong to D₁, not to the stated problem: none are reported unless
  // stage 2 answers.
  lambda_.setZero(m);
  gradient_.setZero(B.cols());
  polished_ = false;
  if (status != Status::kExact) return status;

  // Stage 2: the exact MIN-NORM with Bu = τ* from stage 1's point and working set.
  target_.noalias() = B * u;
  const Scalar largest_weight = demand_weight.maxCoeff();
  const Scalar miss = (demand_weight.array() * (target_ - tau).array().abs()).maxCoeff();
  // τ* = τ when stage 1 (nearly) met it, else the closest attainable B u₁: stage 2 then picks
  // the least D-norm command among those that produce τ* (SLS's second stage).
  // (Unless the last Solve() found this very τ unattainable by a hair with the same B and box —
  // attainability depends on nothing else: a warm re-solve then goes straight to τ* = B u₁.)
  const bool known_unattainable = hair_unattainable_ && internal::SameBytes(hair_tau_, tau) &&
                                  internal::SameBytes(hair_B_, B) && internal::SameBytes(hair_lower_, lower) &&
                                  internal::SameBytes(hair_upper_, upper);
  bool attainable = !known_unattainable && miss <= options_.attainable_tolerance * force_scale * largest_weight;
  // Unattainable: τ* made exact (closest_attainable_polish.h), so that it depends on B, τ and the
  // box only, not on stage 1's start. Not when stage 1 nearly met τ: τ itself is tried first
  // (near rank deficiency the signs of b_jᵀν are below ν's rounding), and the retry polishes.
  if (!attainable && PolishStageOne(B, tau, lower, upper, demand_weight, answer_one_u_, answer_one_state_)) {
    u = answer_one_u_;
    state = answer_one_state_;
    target_.noalias() = B * u;
    attainable = polish_.rank() == m;  // the exact stage 1's free columns span every axis: τ* = τ
  }
  hair_unattainable_ = false;
  if (attainable) target_ = tau;
  const Scalar tolerance = options_.equality_tolerance * force_scale * largest_weight;
  stage_two_.set_max_iterations(options_.stage_two_max_iterations > 0 ? options_.stage_two_max_iterations
                                                                      : 2 * static_cast<int>(B.cols()) + 4);
  // Resuming from the very point where stage 2 stalled last time: it would stall again.
  if (resume && stalled_ && (stalled_from_.array() == u.array()).all() &&
      (stalled_target_.array() == target_.array()).all() && (stalled_lower_.array() == lower.array()).all() &&
      (stalled_upper_.array() == upper.array()).all() && (stalled_preferred_.array() == preferred.array()).all()) {
    return Status::kExact;
  }
  stage_two_target_ = target_;
  // Resuming with last cycle's very τ*, where the face reduction misjudged the face and the plain
  // stage 2 answered: that answer is this one's start and the plain stage 2 finishes at once
  // (the reduction first would spend changes for nothing on an unchanged problem).
  const bool same_target = resume && has_previous_two_ && internal::SameBytes(previous_two_target_, stage_two_target_);
  const bool face_known_misjudged = same_target && previous_face_misjudged_;
  face_pinned_ = attainable || face_known_misjudged
                     ? 0
                     : PinFace(B, tau, lower, upper, preferred, stage_one_d_, demand_weight, epsilon);
  bool face_misjudged = face_known_misjudged;
  const Vector& two_lower = face_pinned_ > 0 ? face_lower_ : lower;
  const Vector& two_upper = face_pinned_ > 0 ? face_upper_ : upper;
  // Resuming: the previous stage-2 answer, if it still produces τ* inside the box, is a feasible
  // start much closer than u₁ (0 changes when nothing changed). Feasible means Bu = τ* to the
  // active set's inconsistency_tolerance (or τ* bit for bit last cycle's), not merely to
  // equality_tolerance: a start 1e-9 off a vertex stalls or cycles in stage 2's phase 1
  // (data/regressions/warm_min_norm_stage_two_previous_start_off_vertex_demand.json).
  bool from_previous = false;
  if (resume && has_previous_two_ && previous_two_u_.size() == u.size()) {
    bool inside = true;
    Scalar terms = stage_two_target_.template lpNorm<Eigen::Infinity>();
    for (Eigen::Index j = 0; j < u.size() && inside; ++j) {
      inside = previous_two_u_[j] >= two_lower[j] && previous_two_u_[j] <= two_upper[j];
      terms += B.col(j).template lpNorm<Eigen::Infinity>() * std::abs(previous_two_u_[j]);
    }
    target_.noalias() = B * previous_two_u_;
    const Scalar previous_miss =
        (demand_weight.array() * (target_ - stage_two_target_).array().abs()).maxCoeff();
    const Scalar rounding = static_cast<Scalar>(options_.active_set.inconsistency_tolerance) * terms * largest_weight;
    if (inside && previous_miss <= tolerance && (same_target || previous_miss <= rounding)) {
      u = previous_two_u_;
      state = previous_two_state_;
      from_previous = true;
      // An actuator the last face reduction pinned and this one does not (τ* left that face) is
      // resumed held at the bound it sits on, not free: free on a vertex of the attainable set,
      // stage 2's first step moves it and its neighbours off that vertex and ends elsewhere than
      // cold. Held, its multiplier decides, as for any other start.
      for (Eigen::Index j = 0; j < u.size(); ++j) {
        if (state[j] != BoundState::kPinned || two_lower[j] == two_upper[j]) continue;
        if (u[j] == two_lower[j]) state[j] = BoundState::kAtLower;
        if (u[j] == two_upper[j]) state[j] = BoundState::kAtUpper;
      }
      // Unchanged τ*: resume the active set's anti-cycling memory too (an actuator released in
      // its last iteration stays free on the bound it left, its outward minimiser degenerate):
      // without it the first iteration holds it again and releases it again, 2 changes for
      // nothing — common once τ* lies exactly on a face (polished).
      if (same_target) {
        stage_two_.ResumeReleased(previous_two_released_, previous_two_released_from_upper_, previous_two_cycled_);
      }
    }
  }
  bool solved = SolveStageTwo(B, two_lower, two_upper, preferred, d, demand_weight, tolerance, u, state, iterations);
  if (!solved && from_previous) {  // the previous answer misled it: from stage 1's point, as cold
    u = answer_one_u_;
    state = answer_one_state_;
    solved = SolveStageTwo(B, two_lower, two_upper, preferred, d, demand_weight, tolerance, u, state, iterations);
  }
  if (!solved && attainable) {
    // Stage 1 came within attainable_tolerance of τ, but no command in the box meets it: τ is
    // unattainable by a hair (on an ill-conditioned B, 1e-8 of the force scale is a long way in
    // u). SLS's second stage then aims at τ* = B u₁, on the face.
    if (!polished_) PolishStageOne(B, tau, lower, upper, demand_weight, answer_one_u_, answer_one_state_);
    stage_two_target_.noalias() = B * answer_one_u_;
    hair_unattainable_ = true;
    hair_tau_ = tau;
    hair_B_ = B;
    hair_lower_ = lower;
    hair_upper_ = upper;
    face_pinned_ = PinFace(B, tau, lower, upper, preferred, stage_one_d_, demand_weight, epsilon);
    u = answer_one_u_;
    state = answer_one_state_;
    solved = SolveStageTwo(B, face_pinned_ > 0 ? face_lower_ : lower, face_pinned_ > 0 ? face_upper_ : upper,
                           preferred, d, demand_weight, tolerance, u, state, iterations);
  }
  if (solved && face_pinned_ > 0) {
    CompleteFaceMultipliers(B, tau, lower, upper, preferred, d, demand_weight, u, state);
  }
  if (!solved && face_pinned_ > 0) {  // the reduction misjudged the face: the plain stage 2
    face_misjudged = true;
    face_pinned_ = 0;
    u = answer_one_u_;
    state = answer_one_state_;
    solved = SolveStageTwo(B, lower, upper, preferred, d, demand_weight, tolerance, u, state, iterations);
  }
  if (!solved) {
    u = answer_one_u_;
    state = answer_one_state_;
    lambda_.setZero(m);
    gradient_.setZero(B.cols());
    stage_two_used_ = false;
    has_previous_two_ = false;
    stalled_ = true;
    stalled_from_ = u;
    stalled_target_ = stage_two_target_;
    stalled_lower_ = lower;
    stalled_upper_ = upper;
    stalled_preferred_ = preferred;
    return Status::kExact;
  }
  stage_two_used_ = true;
  stalled_ = false;
  previous_two_u_ = u;
  previous_two_state_ = state;
  previous_two_target_ = stage_two_target_;
  previous_two_released_ = stage_two_.last_released();
  previous_two_cycled_ = stage_two_.last_cycled();
  previous_two_released_from_upper_ = stage_two_.last_released_from_upper();
  has_previous_two_ = true;
  previous_face_misjudged_ = face_misjudged;
  return Status::kExact;
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::PolishStageOne(const Matrix& B, const Vector& tau, const Vector& lower,
                                            const Vector& upper, const Vector& demand_weight, Vector& u,
                                            Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  polished_ = polish_.Polish(B, tau, lower, upper, stage_one_d_, demand_weight, state,
                             options_.active_set.equality_rank_tolerance, options_.face_cosine,
                             options_.active_set.bound_tolerance, u);
  return polished_;
}

template <typename Scalar>
bool BasicSlsSolver<Scalar>::SolveStageTwo(const Matrix& B, const Vector& lower, const Vector& upper,
                              const Vector& preferred, const Vector& d,
                              const Vector& demand_weight, Scalar tolerance, Vector& u,
                              Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int* iterations) {
  int stage_two_iterations = 0;
  const Status status =
      stage_two_.Solve(B, stage_two_target_, lower, upper, preferred, d, equality_, u, state, &stage_two_iterations);
  *iterations += stage_two_iterations;
  if (status != Status::kExact) return false;
  // Stage 2 counts only if it met τ*: on an inconsistent system (τ a hair outside the
  // attainable set) its subproblems return least-squares multipliers and a point that is
  // neither MIN-NORM nor SLS.
  target_.noalias() = B * u;
  if ((demand_weight.array() * (target_ - stage_two_target_).array().abs()).maxCoeff() > tolerance) return false;
  lambda_ = stage_two_.demand_multiplier();
  gradient_ = stage_two_.bound_multiplier();
  return true;
}

template <typename Scalar>
int BasicSlsSolver<Scalar>::PinFace(const Matrix& B, const Vector& tau, const Vector& lower,
                       const Vector& upper, const Vector& preferred, const Vector& d,
                       const Vector& demand_weight, Scalar epsilon) {
  face_lower_ = lower;
  face_upper_ = upper;
  // ν = W_v²(τ − Bu₁): stage 1 resolves it to about 1e-10 of its size (its multiplier test is
  // relative to the demand term), but not the effort term's share of the multipliers, so the
  // face is judged by b_jᵀν, never by stage 1's working set alone.
  normal_ = tau;
  normal_.noalias() -= B * answer_one_u_;
  normal_.array() *= demand_weight.array().square();
  const Scalar normal_size = normal_.norm();
  int pinned = 0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    const BoundState held = answer_one_state_[j];
    if (held != BoundState::kAtLower && held != BoundState::kAtUpper) continue;
    // b_jᵀν > 0: the demand pushes u_j up. An actuator spanning the face has b_jᵀν = 0 up to
    // stage 1's resolution and to ε times what its effort term could pull over its range (∞
    // or NaN when d_j = 0: never pinned, the effort holds it).
    const Scalar along = B.col(j).dot(normal_);
    const Scalar outward = held == BoundState::kAtUpper ? along : -along;
    const Scalar effort = (std::abs(answer_one_u_[j] - preferred[j]) + (upper[j] - lower[j])) / d[j];
    const Scalar threshold = std::max(options_.face_cosine * B.col(j).norm() * normal_size,
                                      options_.face_dominance * epsilon * effort);
    if (!(outward > threshold)) continue;
    const Scalar bound = held == BoundState::kAtUpper ? upper[j] : lower[j];
    face_lower_[j] = face_upper_[j] = bound;
    ++pinned;
  }
  return pinned;
}

template <typename Scalar>
void BasicSlsSolver<Scalar>::CompleteFaceMultipliers(const Matrix& B, const Vector& tau,
                                        const Vector& lower, const Vector& upper,
                                        const Vector& preferred, const Vector& d,
                                        const Vector& demand_weight, const Vector& u,
                                        const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  // ν = W_v²(τ − Bu), cleaned of rounding along the face (the free columns' span), so that
  // adding αν to λ leaves the free actuators' stationarity untouched.
  normal_ = tau;
  normal_.noalias() -= B * u;
  normal_.array() *= demand_weight.array().square();
  stage_two_.RemoveFreeRange(normal_);
  // The smallest α ≥ 0 with g_j = D_j(u_j − u_p,j) − b_jᵀ(λ + αν) ≤ 0 at ū (b_jᵀν > 0) and
  // ≥ 0 at u̲ (b_jᵀν < 0) for every actuator pinned to the face.
  Scalar alpha = 0.0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    const bool face = face_lower_[j] == face_upper_[j] && lower[j] != upper[j];
    if (!face) continue;
    const Scalar along = B.col(j).dot(normal_);
    const bool outward = face_upper_[j] == upper[j] ? along > 0.0 : along < 0.0;
    if (!outward) continue;
    const Scalar need = ((u[j] - preferred[j]) / d[j] - B.col(j).dot(lambda_)) / along;
    if (std::isfinite(need)) alpha = std::max(alpha, need);
  }
  lambda_ += alpha * normal_;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] == BoundState::kFree) {
      gradient_[j] = 0.0;
      continue;
    }
    const Scalar pull = B.col(j).dot(lambda_);
    const Scalar offset = u[j] - preferred[j];
    gradient_[j] = d[j] >= std::numeric_limits<Scalar>::min()
                       ? offset / d[j] - pull
                       : (offset == 0.0 ? -pull : std::copysign(std::numeric_limits<Scalar>::infinity(), offset));
  }
}

template class BasicSlsSolver<double>;
template class BasicSlsSolver<float>;

}  // namespace ftalloc

#include "prioritized_allocator.h"

#include <algorithm>
#include <cmath>

#include "demand_met.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

// One SlsSolver and the problem it is given, sized once. Rows: the axes of the groups above
// (held at what they achieved), then the stage's own group; a slack stage has one more column
// per own row.
struct PrioritizedAllocator::Stage {
  explicit Stage(const SlsOptions& options) : solver(options) {}
  std::vector<int> rows;
  int held_rows = 0;
  bool slack = false;
  BasicSlsSolver<double> solver;
  Eigen::MatrixXd B;
  Eigen::VectorXd tau, lower, upper, preferred, inverse_weight, demand_weight;
  Eigen::VectorXd u;       // the start, then where a warm start resumes
  Eigen::VectorXd answer;  // the last Solve()'s answer
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state;
  bool has_start = false;
};

PrioritizedAllocator::PrioritizedAllocator(WarmStart warm_start, PrioritizedOptions options)
    : warm_start_(warm_start), options_(std::move(options)) {}

PrioritizedAllocator::~PrioritizedAllocator() = default;

std::string_view PrioritizedAllocator::name() const noexcept {
  if (options_.yaw_last && options_.axis_priority.empty()) {
    return warm_start_ == WarmStart::kWarm ? "warm-prioritized-yaw-last" : "prioritized-yaw-last";
  }
  return warm_start_ == WarmStart::kWarm ? "warm-prioritized-allocation" : "prioritized-allocation";
}

std::string_view PrioritizedAllocator::summary() const noexcept {
  if (options_.yaw_last && options_.axis_priority.empty()) {
    return "prioritized: every axis but yaw (the last) as closely as the box allows, then yaw, then least effort";
  }
  return warm_start_ == WarmStart::kWarm
             ? "prioritized: axis groups met in order as closely as the box allows, then least effort; warm-started"
             : "prioritized: axis groups met in order as closely as the box allows, then least effort";
}

std::vector<int> PrioritizedAllocator::LevelsFor(int axes) const {
  if (!options_.axis_priority.empty()) return options_.axis_priority;
  std::vector<int> levels(static_cast<std::size_t>(axes), 0);
  if (options_.yaw_last && axes >= 3) levels.back() = 1;
  return levels;
}

int PrioritizedAllocator::GroupCount() const {
  if (options_.yaw_last && options_.axis_priority.empty()) return 2;  // on m ≥ 3
  std::vector<int> levels = options_.axis_priority;
  std::sort(levels.begin(), levels.end());
  return std::max<int>(1, static_cast<int>(std::unique(levels.begin(), levels.end()) - levels.begin()));
}

AllocatorTraits PrioritizedAllocator::traits() const noexcept {
  const ProblemClass solves = GroupCount() == 1 ? ProblemClass::kSls : ProblemClass::kHeuristic;
  return {solves, warm_start_ == WarmStart::kWarm, /*allocation_free=*/true, options_.demand_tolerance};
}

void PrioritizedAllocator::reset() noexcept {
  has_start_ = false;
  for (auto& stage : stages_) stage->has_start = false;
}

bool PrioritizedAllocator::BuildStages(int axes, int actuators) {
  if (!options_.axis_priority.empty() && static_cast<int>(options_.axis_priority.size()) != axes) return false;
  groups_.clear();
  const std::vector<int> axis_levels = LevelsFor(axes);
  std::vector<int> levels = axis_levels;
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  for (const int level : levels) {
    groups_.emplace_back();
    for (int i = 0; i < axes; ++i) {
      if (axis_levels[i] == level) groups_.back().push_back(i);
    }
  }
  stages_.clear();
  std::vector<int> above;
  const int count = static_cast<int>(groups_.size());
  for (int k = 0; k <= count; ++k) {
    if (k == count && count == 1) break;  // one group: its SLS answer already has least effort
    auto stage = std::make_unique<Stage>(options_.sls);
    stage->slack = k > 0 && k < count;
    stage->rows = above;
    stage->held_rows = static_cast<int>(above.size());
    if (k < count) stage->rows.insert(stage->rows.end(), groups_[k].begin(), groups_[k].end());
    if (k == count) stage->held_rows = 0;  // the least-effort stage: every row at τ*, SLS meets it
    const int m = static_cast<int>(stage->rows.size());
    const int n = actuators + (stage->slack ? m - stage->held_rows : 0);
    stage->B = Eigen::MatrixXd::Zero(m, n);
    stage->tau.resize(m);
    stage->demand_weight.resize(m);
    stage->lower.resize(n);
    stage->upper.resize(n);
    stage->preferred = Eigen::VectorXd::Zero(n);
    stage->inverse_weight.resize(n);
    stage->u.resize(n);
    stage->answer.resize(n);
    stage->state.resize(n);
    stage->solver.Resize(m, n);
    stages_.push_back(std::move(stage));
    if (k < count) above.insert(above.end(), groups_[k].begin(), groups_[k].end());
  }
  usable_inverse_weight_.resize(actuators);
  built_axes_ = axes;
  built_actuators_ = actuators;
  has_start_ = false;
  return true;
}

void PrioritizedAllocator::SetUpSlackStage(const EffectiveProblem& problem, Stage& stage,
                                           const Eigen::VectorXd& u) const {
  const int n = problem.actuators(), rows = static_cast<int>(stage.rows.size());
  double largest = 0.0;  // max_i w_v,i s_i over the group
  for (int r = stage.held_rows; r < rows; ++r) {
    const int i = stage.rows[r];
    const double scale = problem.axis_force_scale[i] > 0.0 ? problem.axis_force_scale[i] : 1.0;
    largest = std::max(largest, problem.demand_weight[i] * scale);
  }
  for (int r = 0; r < rows; ++r) {
    const int i = stage.rows[r];
    stage.B.row(r).head(n) = problem.B.row(i);
    stage.demand_weight[r] = 1.0;
    if (r < stage.held_rows) {
      stage.tau[r] = problem.B.row(i).dot(u.head(n));  // what the groups above achieved
      continue;
    }
    // Slack σ: (Bu − τ)_i = s_i σ, |σ| ≤ 1 over the box; its effort (w_v,i s_i σ / largest)².
    const double scale = problem.axis_force_scale[i] > 0.0 ? problem.axis_force_scale[i] : 1.0;
    const int column = n + r - stage.held_rows;
    stage.tau[r] = problem.tau[i];
    stage.B(r, column) = -scale;
    stage.lower[column] = -2.0;
    stage.upper[column] = 2.0;
    const double relative = largest / (problem.demand_weight[i] * scale);
    stage.inverse_weight[column] = relative * relative;
  }
  for (int j = 0; j < n; ++j) {
    const double range = problem.upper[j] - problem.lower[j];
    const bool mobile = usable_inverse_weight_[j] > 0.0 && range > 0.0;
    stage.lower[j] = problem.lower[j];
    stage.upper[j] = problem.upper[j];
    stage.preferred[j] = std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j]);
    stage.inverse_weight[j] = mobile ? range * range / options_.stage_regularization : 0.0;
  }
}

void PrioritizedAllocator::SetUpUsableInverseWeights(const EffectiveProblem& problem) {
  const double floor = kUnusableWeight * problem.inverse_weight.maxCoeff();
  usable_inverse_weight_ = problem.inverse_weight;
  for (Eigen::Index j = 0; j < usable_inverse_weight_.size(); ++j) {
    if (usable_inverse_weight_[j] < floor) usable_inverse_weight_[j] = 0.0;
  }
}

Status PrioritizedAllocator::SolveStage(Stage& stage, double force_scale, int* iterations) {
  const bool resume = warm_start_ == WarmStart::kWarm && stage.has_start;
  if (!resume) {
    stage.u = stage.preferred;
    stage.state.setConstant(BoundState::kFree);
  }
  int stage_iterations = 0;
  const Status status = stage.solver.Solve(stage.B, stage.tau, stage.lower, stage.upper, stage.preferred,
                                           stage.inverse_weight, stage.demand_weight, force_scale, stage.u,
                                           stage.state, &stage_iterations, resume);
  *iterations += stage_iterations;
  stage.answer = stage.u;
  stage.u = stage.solver.stage_one_u();
  stage.state = stage.solver.stage_one_state();
  stage.has_start = status != Status::kNumericalFailure;
  return status;
}

namespace {

// A stage that is not a slack stage: rows of `problem` (τ, or τ* = B·u at the least-effort stage)
// and its box, preferred command and effort weights as they are.
void SetUpPlainStage(const EffectiveProblem& problem, const std::vector<int>& rows, const Eigen::VectorXd* achieved_by,
                     Eigen::MatrixXd& B, Eigen::VectorXd& tau, Eigen::VectorXd& demand_weight) {
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const int i = rows[r];
    B.row(r) = problem.B.row(i);
    tau[r] = achieved_by != nullptr ? problem.B.row(i).dot(achieved_by->head(problem.actuators())) : problem.tau[i];
    demand_weight[r] = problem.demand_weight[i];
  }
}

}  // namespace

Status PrioritizedAllocator::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int n = problem.actuators();
  if (problem.axes() != built_axes_ || n != built_actuators_) {
    if (!BuildStages(problem.axes(), n)) {
      solution->SetMessage("axis_priority has %zu entries for %d axes", options_.axis_priority.size(),
                           problem.axes());
      return Status::kInvalidInput;
    }
  }
  solution->iterations = 0;
  if (stages_.size() > 1) SetUpUsableInverseWeights(problem);
  Status status = Status::kExact;
  const Eigen::VectorXd* previous = nullptr;  // the answer of the stage before, n commands first
  for (std::size_t k = 0; k < stages_.size(); ++k) {
    Stage& stage = *stages_[k];
    if (stage.slack) {
      SetUpSlackStage(problem, stage, *previous);
    } else {
      SetUpPlainStage(problem, stage.rows, k == 0 ? nullptr : previous, stage.B, stage.tau, stage.demand_weight);
      stage.lower = problem.lower;
      stage.upper = problem.upper;
      stage.preferred = problem.preferred;
      // MIN-NORM's D = W = W_u²·diag(w) (eq. 32): d = ω/w_u², the inverse weight of eq. 37.
      stage.inverse_weight = stages_.size() == 1 ? problem.inverse_weight : usable_inverse_weight_;
    }
    const Status stage_status = SolveStage(stage, problem.force_scale, &solution->iterations);
    if (stage_status == Status::kNumericalFailure) {
      has_start_ = false;
      solution->SetMessage("stage %zu: the Schur complement could not be decomposed", k + 1);
      return stage_status;
    }
    if (stage_status == Status::kMaxIterations) status = stage_status;
    previous = &stage.answer;
  }
  has_start_ = true;
  const Stage& last = *stages_.back();
  solution->u = last.answer;
  internal::CopyMultipliers(last.solver.demand_multiplier(), last.solver.bound_multiplier(), last.inverse_weight,
                            problem, solution);
  solution->demand_multiplier /= last.solver.multiplier_scale();  // undo SlsSolver's D normalisation
  solution->bound_multiplier /= last.solver.multiplier_scale();
  if (stages_.size() == 1) {
    return internal::SlsAnswerStatus(problem, status, last.solver.used_exact_stage(), options_.demand_tolerance,
                                     solution);
  }
  if (status == Status::kMaxIterations) {
    solution->SetMessage("a stage stopped after its iteration cap (%d working-set changes in all)",
                         solution->iterations);
    return status;
  }
  std::size_t penalty_stage = 0;  // the first stage whose exact step failed, 1-based; 0: none
  for (std::size_t k = stages_.size(); k-- > 0;) {
    if (!stages_[k]->solver.used_exact_stage()) penalty_stage = k + 1;
  }
  const bool exact_stages = penalty_stage == 0;
  solution->diagnostics.penalty_stage = !exact_stages;
  if (!exact_stages) solution->SetMessage("stage %zu's exact step failed: its penalty answer was kept", penalty_stage);
  if (DemandMet(problem, solution->u, options_.demand_tolerance)) return Status::kExact;
  solution->diagnostics.closest_attainable = true;
  solution->AppendMessage("%stau unattainable: groups met in priority order, then least effort",
                          exact_stages ? "" : "; ");
  return Status::kBestEffort;
}

}  // namespace ftalloc

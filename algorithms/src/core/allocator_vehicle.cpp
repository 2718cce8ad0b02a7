// Allocator's per-cycle interface: the vehicle set once, changes announced, a demand per cycle.
// The vehicle lives in the builder (its stored inputs); each call validates what it is given
// before it touches them, so that a rejected call changes nothing.

#include "ftalloc/allocator.h"
#include "ftalloc/validation.h"
#include "sizing_guard.h"

namespace ftalloc {
namespace {

bool Reject(Solution* solution) {
  solution->status = Status::kInvalidInput;
  return false;
}

void StartCall(Solution* solution) {
  solution->iterations = 0;
  solution->rank = -1;
}

}  // namespace

bool Allocator::set_vehicle(const Problem& vehicle, Solution* solution) noexcept {
  if (solution == nullptr) return false;
  StartCall(solution);
  if (!ValidateVehicle(vehicle, solution)) return Reject(solution);
  has_vehicle_ = false;
  // Set-up time: allocates when the sizes change.
  if (RunGuarded([&] { builder_.Build(vehicle); }) != StepOutcome::kCompleted) {
    solution->SetMessage("out of memory while preparing a %d×%d vehicle", vehicle.axes(), vehicle.actuators());
    solution->status = Status::kNumericalFailure;
    return false;
  }
  has_vehicle_ = true;
  solution->ClearMessage();
  return true;
}

bool Allocator::set_effectiveness(const Eigen::MatrixXd& B, Solution* solution) noexcept {
  if (solution == nullptr) return false;
  StartCall(solution);
  if (!has_vehicle_) return solution->SetMessage("B: no vehicle to change (call set_vehicle first)"), Reject(solution);
  const EffectiveProblem& vehicle = builder_.effective();
  if (B.rows() != vehicle.axes() || B.cols() != vehicle.actuators()) {
    solution->SetMessage("B: %d×%d, the vehicle's is %d×%d", static_cast<int>(B.rows()), static_cast<int>(B.cols()),
                         vehicle.axes(), vehicle.actuators());
    return Reject(solution);
  }
  if (!ValidateEffectiveness(B, solution)) return Reject(solution);
  builder_.ReplaceEffectiveness(B);
  solution->ClearMessage();
  return true;
}

bool Allocator::set_health(const std::vector<ActuatorHealth>& health, Solution* solution) noexcept {
  if (solution == nullptr) return false;
  StartCall(solution);
  if (!has_vehicle_) return solution->SetMessage("health: no vehicle to change (call set_vehicle first)"), Reject(solution);
  const int actuators = builder_.effective().actuators();
  if (static_cast<int>(health.size()) != actuators) {
    solution->SetMessage("health: %d entries, the vehicle has %d actuators", static_cast<int>(health.size()), actuators);
    return Reject(solution);
  }
  if (!ValidateHealth(health, builder_.input_lower(), builder_.input_upper(), solution)) return Reject(solution);
  builder_.ReplaceHealth(health);
  solution->ClearMessage();
  return true;
}

bool Allocator::AcceptsDemand(const Eigen::VectorXd& tau, const Eigen::VectorXd* previous_command,
                              Solution* solution) const noexcept {
  if (!has_vehicle_) return solution->SetMessage("tau: no vehicle (call set_vehicle first)"), Reject(solution);
  const EffectiveProblem& vehicle = builder_.effective();
  if (tau.size() != vehicle.axes()) {
    solution->SetMessage("tau: %d entries, the vehicle has %d axes", static_cast<int>(tau.size()), vehicle.axes());
    return Reject(solution);
  }
  if (previous_command == nullptr && builder_.has_rate_limits()) {
    solution->SetMessage("previous_command: required by the vehicle's rate limits (allocate(tau, previous_command))");
    return Reject(solution);
  }
  if (previous_command != nullptr) {
    if (!builder_.has_rate_limits()) {
      solution->SetMessage("previous_command: the vehicle has no rate limits (allocate(tau) is the cycle)");
      return Reject(solution);
    }
    if (previous_command->size() != vehicle.actuators()) {
      solution->SetMessage("previous_command: %d entries, the vehicle has %d actuators",
                           static_cast<int>(previous_command->size()), vehicle.actuators());
      return Reject(solution);
    }
  }
  return ValidateCycleDemand(tau, previous_command, solution) || Reject(solution);
}

Status Allocator::allocate(const Eigen::VectorXd& tau, Solution* solution) noexcept {
  if (solution == nullptr) return Status::kInvalidInput;
  StartCall(solution);
  if (!AcceptsDemand(tau, nullptr, solution)) return solution->status;
  return Cycle(tau, tau, solution);  // without rate limits the previous command is not read
}

Status Allocator::allocate(const Eigen::VectorXd& tau, const Eigen::VectorXd& previous_command,
                           Solution* solution) noexcept {
  if (solution == nullptr) return Status::kInvalidInput;
  StartCall(solution);
  if (!AcceptsDemand(tau, &previous_command, solution)) return solution->status;
  return Cycle(tau, previous_command, solution);
}

Status Allocator::Cycle(const Eigen::VectorXd& tau, const Eigen::VectorXd& previous_command,
                        Solution* solution) noexcept {
  const EffectiveProblem& vehicle = builder_.effective();
  const StepOutcome sized = RunGuarded([&] {  // a Solution new to this allocator: sized once
    SizeSolution(solution, vehicle.axes(), vehicle.actuators());
  });
  if (sized != StepOutcome::kCompleted) {
    solution->SetMessage("out of memory while sizing a %d×%d solution", vehicle.axes(), vehicle.actuators());
    solution->status = Status::kNumericalFailure;
    return solution->status;
  }
  builder_.UpdateDemand(tau, previous_command);
  return Solve(solution);
}

}  // namespace ftalloc

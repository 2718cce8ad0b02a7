// Allocator's per-cycle interface: the vehicle set once, changes announced, a demand per cycle.
#include <new>

#include "ftalloc/allocator.h"
#include "ftalloc/validation.h"

namespace ftalloc {
namespace {

bool Reject(Solution* solution) {
  solution->status = Status::kInvalidInput;
  return false;
}

Status Rejected(Solution* solution) {
  solution->status = Status::kInvalidInput;
  return solution->status;
}

void StartCall(Solution* solution) {
  solution->iterations = 0;
  solution->rank = -1;
}

}  // namespace

bool Allocator::set_vehicle(const Problem& vehicle, Solution* solution) noexcept {
  if (solution == nullptr) return false;
  StartCall(solution);
  try {
    candidate_ = vehicle;  // set-up time: may allocate
    if (candidate_.tau.size() == 0) candidate_.tau = Eigen::VectorXd::Zero(vehicle.axes());
  } catch (const std::bad_alloc&) {
    solution->SetMessage("out of memory while copying a %d×%d vehicle", vehicle.axes(), vehicle.actuators());
    solution->status = Status::kNumericalFailure;
    return false;
  }
  return AdoptCandidate(solution);
}

bool Allocator::set_effectiveness(const Eigen::MatrixXd& B, Solution* solution) noexcept {
  if (solution == nullptr) return false;
  StartCall(solution);
  if (!has_vehicle_) return solution->SetMessage("B: no vehicle to change (call set_vehicle first)"), Reject(solution);
  if (B.rows() != vehicle_.B.rows() || B.cols() != vehicle_.B.cols()) {
    solution->SetMessage("B: %d×%d, the vehicle's is %d×%d", static_cast<int>(B.rows()), static_cast<int>(B.cols()),
                         vehicle_.axes(), vehicle_.actuators());
    return Reject(solution);
  }
  candidate_.B = B;  // same size: no allocation
  return AdoptCandidate(solution);
}

bool Allocator::set_health(const std::vector<ActuatorHealth>& health, Solution* solution) noexcept {
  if (solution == nullptr) return false;
  StartCall(solution);
  if (!has_vehicle_) return solution->SetMessage("health: no vehicle to change (call set_vehicle first)"), Reject(solution);
  if (static_cast<int>(health.size()) != vehicle_.actuators()) {
    solution->SetMessage("health: %d entries, the vehicle has %d actuators", static_cast<int>(health.size()),
                         vehicle_.actuators());
    return Reject(solution);
  }
  try {
    candidate_.health = health;  // n entries: allocates only the first time
  } catch (const std::bad_alloc&) {
    solution->SetMessage("out of memory while copying the health of %d actuators", vehicle_.actuators());
    solution->status = Status::kNumericalFailure;
    candidate_.health = vehicle_.health;
    return false;
  }
  return AdoptCandidate(solution);
}

bool Allocator::AdoptCandidate(Solution* solution) noexcept {
  if (!ValidateProblem(candidate_, solution)) {
    try {
      if (has_vehicle_) candidate_ = vehicle_;  // allocates only after a vehicle of other sizes
    } catch (const std::bad_alloc&) {
      has_vehicle_ = false;  // cannot keep a copy to change: the next change needs set_vehicle
    }
    return Reject(solution);
  }
  try {
    builder_.Build(candidate_);
    vehicle_ = candidate_;  // allocates only when the sizes change
  } catch (const std::bad_alloc&) {
    solution->SetMessage("out of memory while preparing a %d×%d vehicle", candidate_.axes(), candidate_.actuators());
    solution->status = Status::kNumericalFailure;
    has_vehicle_ = false;
    return false;
  }
  has_vehicle_ = true;
  solution->ClearMessage();
  return true;
}

Status Allocator::allocate(const Eigen::VectorXd& tau, Solution* solution) noexcept {
  if (solution == nullptr) return Status::kInvalidInput;
  StartCall(solution);
  if (!has_vehicle_) return solution->SetMessage("tau: no vehicle (call set_vehicle first)"), Rejected(solution);
  if (vehicle_.rate_limit.size() != 0) {
    solution->SetMessage("previous_command: required by the vehicle's rate limits (allocate(tau, previous_command))");
    return Rejected(solution);
  }
  if (tau.size() != vehicle_.tau.size()) {
    solution->SetMessage("tau: %d entries, the vehicle has %d axes", static_cast<int>(tau.size()), vehicle_.axes());
    return Rejected(solution);
  }
  candidate_.tau = tau;
  return Cycle(solution);
}

Status Allocator::allocate(const Eigen::VectorXd& tau, const Eigen::VectorXd& previous_command,
                           Solution* solution) noexcept {
  if (solution == nullptr) return Status::kInvalidInput;
  StartCall(solution);
  if (!has_vehicle_) return solution->SetMessage("tau: no vehicle (call set_vehicle first)"), Rejected(solution);
  if (tau.size() != vehicle_.tau.size()) {
    solution->SetMessage("tau: %d entries, the vehicle has %d axes", static_cast<int>(tau.size()), vehicle_.axes());
    return Rejected(solution);
  }
  if (vehicle_.rate_limit.size() == 0) {
    solution->SetMessage("previous_command: the vehicle has no rate limits (allocate(tau) is the cycle)");
    return Rejected(solution);
  }
  if (previous_command.size() != vehicle_.actuators()) {
    solution->SetMessage("previous_command: %d entries, the vehicle has %d actuators",
                         static_cast<int>(previous_command.size()), vehicle_.actuators());
    return Rejected(solution);
  }
  candidate_.tau = tau;
  candidate_.previous_command = previous_command;  // n, as the vehicle's: no allocation
  return Cycle(solution);
}

Status Allocator::Cycle(Solution* solution) noexcept {
  if (!ValidateDemand(candidate_, solution)) {
    candidate_.tau = vehicle_.tau;  // same sizes: no allocation
    candidate_.previous_command = vehicle_.previous_command;
    return Rejected(solution);
  }
  try {
    solution->u.resize(vehicle_.actuators());  // a Solution new to this allocator: sized once
    solution->tau_achieved.resize(vehicle_.axes());
  } catch (const std::bad_alloc&) {
    solution->SetMessage("out of memory while sizing a %d×%d solution", vehicle_.axes(), vehicle_.actuators());
    solution->status = Status::kNumericalFailure;
    return solution->status;
  }
  vehicle_.tau = candidate_.tau;
  vehicle_.previous_command = candidate_.previous_command;
  builder_.UpdateDemand(vehicle_);
  return Solve(solution);
}

}  // namespace ftalloc

#include "problem_record.h"

#include <cmath>
#include <limits>

namespace ftalloc::embedded {
namespace {

enum Flag { kPreferred = 1, kActuatorWeight = 2, kDemandWeight = 4 };

void Read(const double*& cursor, Eigen::Index size, Eigen::VectorXd* out) {
  out->resize(size);
  for (Eigen::Index i = 0; i < size; ++i) (*out)[i] = *cursor++;
}

void Append(const Eigen::VectorXd& values, std::vector<double>* records) {
  records->insert(records->end(), values.data(), values.data() + values.size());
}

}  // namespace

int ReadProblemRecord(const double* record, Problem* problem) {
  const double* cursor = record;
  const int m = static_cast<int>(*cursor++);
  const int n = static_cast<int>(*cursor++);
  problem->gamma = *cursor++;
  problem->fault_model = *cursor++ == 0.0 ? FaultModel::kWeightOnly : FaultModel::kEffectivenessAware;
  const int flags = static_cast<int>(*cursor++);
  problem->B.resize(m, n);
  for (Eigen::Index k = 0; k < problem->B.size(); ++k) problem->B.data()[k] = *cursor++;
  Read(cursor, m, &problem->tau);
  Read(cursor, n, &problem->lower);
  Read(cursor, n, &problem->upper);
  Read(cursor, (flags & kPreferred) ? n : 0, &problem->preferred);
  Read(cursor, (flags & kActuatorWeight) ? n : 0, &problem->actuator_weight);
  Read(cursor, (flags & kDemandWeight) ? m : 0, &problem->demand_weight);
  problem->health.resize(static_cast<std::size_t>(n));
  for (ActuatorHealth& health : problem->health) health.effectiveness = *cursor++;
  for (ActuatorHealth& health : problem->health) health.range = *cursor++;
  for (ActuatorHealth& health : problem->health) {
    const double stuck = *cursor++;
    health.stuck = std::isnan(stuck) ? std::nullopt : std::optional<double>(stuck);
  }
  problem->previous_command.resize(0);
  problem->rate_limit.resize(0);
  problem->cycle_time = 0.0;
  return static_cast<int>(cursor - record);
}

bool AppendProblemRecord(const Problem& problem, std::vector<double>* records) {
  if (problem.has_rate_limits()) return false;
  const int m = problem.axes(), n = problem.actuators();
  const int flags = (problem.preferred.size() ? kPreferred : 0) |
                    (problem.actuator_weight.size() ? kActuatorWeight : 0) |
                    (problem.demand_weight.size() ? kDemandWeight : 0);
  records->insert(records->end(), {double(m), double(n), problem.gamma,
                                   problem.fault_model == FaultModel::kWeightOnly ? 0.0 : 1.0, double(flags)});
  records->insert(records->end(), problem.B.data(), problem.B.data() + problem.B.size());
  Append(problem.tau, records);
  Append(problem.lower, records);
  Append(problem.upper, records);
  Append(problem.preferred, records);
  Append(problem.actuator_weight, records);
  Append(problem.demand_weight, records);
  const auto health = [&](int j) {
    return problem.health.empty() ? ActuatorHealth{} : problem.health[static_cast<std::size_t>(j)];
  };
  for (int j = 0; j < n; ++j) records->push_back(health(j).effectiveness);
  for (int j = 0; j < n; ++j) records->push_back(health(j).range);
  for (int j = 0; j < n; ++j) {
    records->push_back(health(j).stuck.value_or(std::numeric_limits<double>::quiet_NaN()));
  }
  return true;
}

}  // namespace ftalloc::embedded

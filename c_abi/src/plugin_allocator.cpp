#include "plugin_allocator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plugin_defects.h"

namespace ftalloc::plugins {
namespace {

bool StatusAllowed(int status) {
  return status == FTALLOC_EXACT || status == FTALLOC_BEST_EFFORT || status == FTALLOC_MAX_ITERATIONS ||
         status == FTALLOC_NUMERICAL_FAILURE;
}

const char* StatusName(int status) { return ToString(static_cast<Status>(status)).data(); }  // allowed ones only

ftalloc_plugin_problem AsPluginProblem(const EffectiveProblem& p, const unsigned char* free) {
  return ftalloc_plugin_problem{p.axes(),           p.actuators(),          p.B.data(),
                                p.tau.data(),       p.lower.data(),         p.upper.data(),
                                p.preferred.data(), p.inverse_weight.data(), p.demand_weight.data(),
                                p.gamma,            free,                   p.axis_force_scale.data()};
}

void SetPreferredClamped(const EffectiveProblem& p, Solution* solution) {
  for (int j = 0; j < p.actuators(); ++j) solution->u[j] = std::clamp(p.preferred[j], p.lower[j], p.upper[j]);
}

}  // namespace

bool FindDefect(int status, const ftalloc_plugin_problem& p, const double* u, char* what, std::size_t size) {
  if (!StatusAllowed(status)) {
    std::snprintf(what, size, "returned status %d, not one of exact, best-effort, max-iterations, numerical-failure",
                  status);
    return true;
  }
  for (int j = 0; j < p.actuators; ++j) {
    if (!std::isfinite(u[j])) {
      std::snprintf(what, size, "returned u[%d] = %g (status %s)", j, u[j], StatusName(status));
      return true;
    }
    if (u[j] < p.lower[j] || u[j] > p.upper[j]) {
      std::snprintf(what, size, "returned u[%d] = %.17g outside [%.17g, %.17g] (status %s)", j, u[j], p.lower[j],
                    p.upper[j], StatusName(status));
      return true;
    }
  }
  return false;
}

PluginAllocator::PluginAllocator(std::shared_ptr<const PluginAllocatorType> type, void* instance)
    : type_(std::move(type)), instance_(instance) {}

PluginAllocator::~PluginAllocator() {
  if (type_->api.destroy != nullptr) type_->api.destroy(instance_);
}

AllocatorTraits PluginAllocator::traits() const noexcept {
  const ftalloc_traits& t = type_->api.traits;
  AllocatorTraits traits;
  traits.solves = static_cast<ProblemClass>(t.solves);
  traits.warm_start = t.warm_start != 0;
  traits.allocation_free = t.allocation_free != 0;
  traits.demand_tolerance = t.demand_tolerance;
  traits.epsilon = t.epsilon;
  return traits;
}

void PluginAllocator::reset() noexcept {
  if (type_->api.reset != nullptr) type_->api.reset(instance_);
}

Status PluginAllocator::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int n = problem.actuators();
  free_.resize(static_cast<std::size_t>(n));  // sized on the first call with n, kept after
  for (int j = 0; j < n; ++j) free_[j] = problem.free[j] ? 1 : 0;
  const ftalloc_plugin_problem given = AsPluginProblem(problem, free_.data());
  ftalloc_plugin_result result{};
  int status;
  {
    const PluginCallScope scope(type_->library.c_str(), type_->name.c_str(), &given);
    status = type_->api.allocate(instance_, &given, solution->u.data(), &result);
  }
  solution->iterations = result.iterations;
  result.message[sizeof result.message - 1] = '\0';
  if (status == FTALLOC_NUMERICAL_FAILURE) {  // its u is not read: u_p clamped into the box is sent
    SetPreferredClamped(problem, solution);
    solution->SetMessage("%s", result.message[0] != '\0' ? result.message : "the plugin reported a numerical failure");
    return Status::kNumericalFailure;
  }
  char what[256];
  if (!FindDefect(status, given, solution->u.data(), what, sizeof what)) {
    if (result.message[0] != '\0') solution->SetMessage("%s", result.message);
    return static_cast<Status>(status);
  }
  RecordPluginDefect(type_->library.c_str(), type_->name.c_str(), what, given);
  SetPreferredClamped(problem, solution);
  solution->SetMessage("plugin defect: %s %s", type_->name.c_str(), what);
  return Status::kNumericalFailure;
}

}  // namespace ftalloc::plugins

#include "ftalloc/reference/fault_margins.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/demand_sets.h"

namespace ftalloc::reference {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// max t ∈ [0, hi] with t·direction attainable, by bisection ({t : t d ∈ A} is an interval).
double LargestAlong(AttainabilityOracle& oracle, const Eigen::VectorXd& direction, double hi, double tolerance) {
  if (!(hi > 0.0)) return 0.0;
  if (oracle.Attainable(hi * direction)) return hi;
  double lo = 0.0;
  for (int step = 0; step < 200 && hi - lo > tolerance * hi; ++step) {
    const double mid = 0.5 * (lo + hi);
    (oracle.Attainable(mid * direction) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

AttainabilityOracle::AttainabilityOracle(std::unique_ptr<Allocator> sls, Problem problem)
    : sls_(std::move(sls)), problem_(std::move(problem)) {
  const int n = problem_.actuators();
  weights_[0] = Eigen::VectorXd::Ones(n);
  weights_[1] = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  weights_[2] = Eigen::VectorXd::LinSpaced(n, 2.0, 1.0);
}

bool AttainabilityOracle::Attainable(const Eigen::VectorXd& tau) {
  problem_.tau = tau;
  for (const Eigen::VectorXd& weight : weights_) {
    problem_.actuator_weight = weight;
    const Status status = sls_->allocate(problem_, &solution_);
    if (status == Status::kExact) return true;
    // A stall leaves a miss of ~1e-7 of ‖τ‖; a clearly unattainable τ is not worth retrying.
    if (!solution_.IsUsable() || (solution_.tau_achieved - tau).norm() > 1e-4 * std::max(tau.norm(), 1e-300)) {
      return false;
    }
  }
  return false;
}

double SupportFunction(const Eigen::MatrixXd& B, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                       const Eigen::VectorXd& direction) {
  const Eigen::VectorXd c = B.transpose() * direction;
  double h = 0.0;
  for (Eigen::Index j = 0; j < c.size(); ++j) h += std::max(c[j] * lower[j], c[j] * upper[j]);
  return h;
}

std::vector<Eigen::VectorXd> MarginDemands(const Vehicle& vehicle, const MarginOptions& options, DemandKind kind) {
  const Problem healthy = VehicleProblem(vehicle, nullptr, FaultModel::kEffectivenessAware);
  const std::uint64_t seed =
      options.seed ^ std::hash<std::string>{}(vehicle.name + "/margins/" + DemandKindName(kind));
  return MakeDemands(healthy, kind, options.demands_per_set, seed);
}

bool ComputeMargins(const Vehicle& vehicle, const MarginOptions& options, const Registry& registry,
                    VehicleMargins* out, std::string* error) {
  const RegisteredAllocator* sls = registry.Find("active-set-sls");
  if (sls == nullptr) {
    *error = "the allocator 'active-set-sls' that decides attainability is not registered";
    return false;
  }
  out->vehicle = vehicle.name;
  out->cases.clear();
  const auto attainable = MarginDemands(vehicle, options, DemandKind::kAttainable);
  const auto boundary = MarginDemands(vehicle, options, DemandKind::kBoundary);

  std::vector<const FaultCase*> cases = {nullptr};
  for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
  for (const FaultCase* fault : cases) {
    FaultCaseMargins margins;
    margins.fault_case = fault ? fault->name : "healthy";
    margins.demands_per_set = options.demands_per_set;
    const Problem problem = VehicleProblem(vehicle, fault, FaultModel::kEffectivenessAware);
    AttainabilityOracle oracle(sls->create(), problem);
    auto share = [&](const std::vector<Eigen::VectorXd>& demands) {
      int met = 0;
      for (const Eigen::VectorXd& tau : demands) met += oracle.Attainable(tau) ? 1 : 0;
      return demands.empty() ? 0.0 : static_cast<double>(met) / static_cast<double>(demands.size());
    };
    margins.attainable_share = share(attainable);
    margins.boundary_share = share(boundary);

    // A = stuck force + {B_e u : u in the free box}; removed columns of B_e are 0.
    EffectiveProblemBuilder builder;
    builder.Build(problem);
    const EffectiveProblem& e = builder.effective();
    Eigen::VectorXd fixed_force = Eigen::VectorXd::Zero(problem.axes());
    for (int j = 0; j < problem.actuators(); ++j) {
      if (!e.free[j]) fixed_force += builder.model_B().col(j) * builder.removed_command()[j];
    }
    const bool zero_attainable = oracle.Attainable(Eigen::VectorXd::Zero(problem.axes()));
    for (int i = 0; i < problem.axes(); ++i) {
      AxisMargin axis;
      axis.axis = vehicle.axes[static_cast<std::size_t>(i)];
      const Eigen::VectorXd unit = Eigen::VectorXd::Unit(problem.axes(), i);
      axis.support_max = fixed_force[i] + SupportFunction(e.B, e.lower, e.upper, unit);
      axis.support_min = fixed_force[i] - SupportFunction(e.B, e.lower, e.upper, -unit);
      if (zero_attainable) {
        axis.pure_max = LargestAlong(oracle, unit, axis.support_max, options.bisection_tolerance);
        axis.pure_min = 0.0 - LargestAlong(oracle, -unit, -axis.support_min, options.bisection_tolerance);  // +0, not −0
      } else {
        axis.pure_max = axis.pure_min = kNaN;
      }
      margins.axes.push_back(axis);
    }
    out->cases.push_back(std::move(margins));
  }
  return true;
}

nlohmann::json MarginsToJson(const std::vector<VehicleMargins>& margins, const MarginOptions& options) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json out = {
      {"provenance", Provenance()},
      {"options", {{"demands_per_set", options.demands_per_set}, {"seed", options.seed},
                   {"bisection_tolerance", options.bisection_tolerance},
                   {"attainability", "active-set-sls status exact (B u = tau to 1e-9 of the force scale), retried with two other actuator weightings before a demand counts as unattainable"},
                   {"fault_model", "effectiveness-aware"}}},
      {"definitions",
       {{"support_max", "max e_i^T B u over the faulted box (other axes free)"},
        {"pure_max", "max t >= 0 with t e_i attainable and the other axes 0 (bisection)"},
        {"attainable_share", "share of the healthy attainable demand set attainable under the fault"},
        {"boundary_share", "share of the healthy boundary (vertex) demand set attainable under the fault"}}},
      {"vehicles", nlohmann::json::array()}};
  for (const VehicleMargins& v : margins) {
    nlohmann::json cases = nlohmann::json::array();
    for (const FaultCaseMargins& c : v.cases) {
      nlohmann::json axes = nlohmann::json::array();
      for (const AxisMargin& a : c.axes) {
        axes.push_back({{"axis", AxisName(a.axis)}, {"support_max", number(a.support_max)},
                        {"support_min", number(a.support_min)}, {"pure_max", number(a.pure_max)},
                        {"pure_min", number(a.pure_min)}});
      }
      cases.push_back({{"fault_case", c.fault_case}, {"attainable_share", c.attainable_share},
                       {"boundary_share", c.boundary_share}, {"demands_per_set", c.demands_per_set},
                       {"axes", axes}});
    }
    out["vehicles"].push_back({{"vehicle", v.vehicle}, {"cases", cases}});
  }
  return out;
}

std::string MarginsTable(const std::vector<VehicleMargins>& margins) {
  std::ostringstream out;
  char line[256];
  for (const VehicleMargins& v : margins) {
    std::snprintf(line, sizeof line, "%s\n%-52s %6s %6s %4s %10s %10s %10s %10s\n", v.vehicle.c_str(), "fault case",
                  "att%", "bnd%", "axis", "pure_min", "pure_max", "supp_min", "supp_max");
    out << line;
    for (const FaultCaseMargins& c : v.cases) {
      for (std::size_t i = 0; i < c.axes.size(); ++i) {
        const AxisMargin& a = c.axes[i];
        char shares[32] = "";
        if (i == 0) std::snprintf(shares, sizeof shares, "%6.1f %6.1f", 100 * c.attainable_share, 100 * c.boundary_share);
        std::snprintf(line, sizeof line, "%-52.52s %13s %4s %10.3f %10.3f %10.3f %10.3f\n",
                      i == 0 ? c.fault_case.c_str() : "", shares, AxisName(a.axis), a.pure_min, a.pure_max,
                      a.support_min, a.support_max);
        out << line;
      }
    }
    out << '\n';
  }
  out << "att%/bnd%: share of the healthy attainable / boundary demand sets still attainable (active-set-sls exact).\n"
         "pure_min/max: largest force (N) or moment (N·m) along the axis with the other axes at 0 (bisection, exact\n"
         "attainability; nan: 0 itself unattainable). supp_min/max: extreme of that axis over the attainable set,\n"
         "other axes free (support function, exact).\n";
  return out.str();
}

}  // namespace ftalloc::reference

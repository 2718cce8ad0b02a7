#include "ftalloc/reference/comparison.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/percentile.h"
#include "ftalloc/reference/solve_metrics.h"

namespace ftalloc::reference {
namespace {

constexpr DemandKind kKinds[] = {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable};

ComparisonRow MeasureSet(const std::string& allocator_name, const RegisteredAllocator& entry,
                         const AllocatorConfig& config, Problem problem, const std::vector<Eigen::VectorXd>& demands,
                         bool keep_latency_samples) {
  ComparisonRow row;
  row.allocator = allocator_name;
  std::unique_ptr<Allocator> allocator = entry.Create(config);  // fresh warm-start state per set
  EffectiveProblemBuilder faulted;
  faulted.Build(problem);
  Solution solution;
  std::vector<double> latency_us;
  double error_sum = 0.0, effort_sum = 0.0, iteration_sum = 0.0;
  for (const Eigen::VectorXd& tau : demands) {
    problem.tau = tau;
    const auto start = std::chrono::steady_clock::now();
    const Status status = allocator->allocate(problem, &solution);
    const auto stop = std::chrono::steady_clock::now();
    latency_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    ++row.solves;
    ++row.status_count[static_cast<int>(status)];
    if (!solution.IsUsable()) continue;
    faulted.UpdateDemand(problem);
    const double error = RelativeExcess(problem, faulted.effective(), solution.tau_achieved, 0.0);
    error_sum += error;
    row.max_error = std::max(row.max_error, error);
    effort_sum += solution.u.norm();
    iteration_sum += solution.iterations;
    row.max_iterations = std::max(row.max_iterations, solution.iterations);
    row.bound_violations += CountBoundViolations(faulted, solution.u);
  }
  const double n = std::max(1, row.solves);
  row.mean_error = error_sum / n;
  row.mean_effort = effort_sum / n;
  row.mean_iterations = iteration_sum / n;
  row.latency_p50_us = Percentile(latency_us, 0.50);
  row.latency_p99_us = Percentile(latency_us, 0.99);
  row.latency_max_us = latency_us.empty() ? 0.0 : *std::max_element(latency_us.begin(), latency_us.end());
  if (keep_latency_samples) row.latency_samples_us = std::move(latency_us);
  return row;
}

}  // namespace

bool RunComparison(const std::vector<Vehicle>& vehicles, const ComparisonOptions& options,
                   const Registry& registry, std::vector<ComparisonRow>* rows, std::string* error) {
  std::vector<std::string> names = options.allocators.empty() ? registry.names() : options.allocators;
  for (const std::string& name : names) {
    if (registry.Find(name) == nullptr) {
      *error = "unknown allocator '" + name + "' (ftalloc list shows the registered ones)";
      return false;
    }
  }
  rows->clear();
  for (const Vehicle& vehicle : vehicles) {
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
    for (const FaultCase* fault : cases) {
      const std::string fault_name = fault ? fault->name : "healthy";
      const Problem problem = VehicleProblem(vehicle, fault, options.fault_model);
      for (DemandKind kind : kKinds) {
        // Seeded from the cell's names so that adding a vehicle or fault case leaves the
        // demand sets of the others unchanged.
        const std::uint64_t seed =
            options.seed ^ std::hash<std::string>{}(vehicle.name + "/" + fault_name + "/" + DemandKindName(kind));
        const auto demands = MakeDemands(problem, kind, options.demands_per_set, seed);
        for (const std::string& name : names) {
          ComparisonRow row = MeasureSet(name, *registry.Find(name), {vehicle.axis_priority}, problem, demands,
                                         options.keep_latency_samples);
          row.vehicle = vehicle.name;
          row.fault_case = fault_name;
          row.demand_kind = DemandKindName(kind);
          rows->push_back(std::move(row));
        }
      }
    }
  }
  return true;
}

nlohmann::json ComparisonToJson(const std::vector<ComparisonRow>& rows, const ComparisonOptions& options,
                                const std::vector<Vehicle>& vehicles) {
  nlohmann::json vehicle_names = nlohmann::json::array();
  for (const Vehicle& v : vehicles) vehicle_names.push_back(v.name);
  nlohmann::json out = {
      {"provenance", Provenance()},
      {"options", {{"demands_per_set", options.demands_per_set}, {"seed", options.seed},
                   {"fault_model", std::string(ToString(options.fault_model))},
                   {"latency_samples", options.keep_latency_samples}}},
      {"vehicles", vehicle_names},
      {"rows", nlohmann::json::array()}};
  for (const ComparisonRow& r : rows) {
    nlohmann::json status = nlohmann::json::object();
    for (int s = 0; s < 6; ++s) {
      if (r.status_count[s] > 0) status[std::string(ToString(static_cast<Status>(s)))] = r.status_count[s];
    }
    out["rows"].push_back({{"vehicle", r.vehicle}, {"fault_case", r.fault_case},
                           {"demand_kind", r.demand_kind}, {"allocator", r.allocator},
                           {"solves", r.solves}, {"status", status},
                           {"mean_error", r.mean_error}, {"max_error", r.max_error},
                           {"mean_effort", r.mean_effort}, {"bound_violations", r.bound_violations},
                           {"mean_iterations", r.mean_iterations}, {"max_iterations", r.max_iterations},
                           {"latency_p50_us", r.latency_p50_us}, {"latency_p99_us", r.latency_p99_us},
                           {"latency_max_us", r.latency_max_us}});
    if (options.keep_latency_samples) out["rows"].back()["latency_samples_us"] = r.latency_samples_us;
  }
  return out;
}

std::string ComparisonToCsv(const std::vector<ComparisonRow>& rows) {
  std::ostringstream csv;
  csv << "vehicle,fault_case,demand_kind,allocator,solves,exact,best_effort,max_iterations,invalid_input,"
         "numerical_failure,mean_error,max_error,mean_effort,bound_violations,mean_iterations,"
         "max_iterations_seen,latency_p50_us,latency_p99_us,latency_max_us\n";
  for (const ComparisonRow& r : rows) {
    csv << '"' << r.vehicle << "\",\"" << r.fault_case << "\"," << r.demand_kind << ',' << r.allocator << ','
        << r.solves;
    for (Status s : {Status::kExact, Status::kBestEffort, Status::kMaxIterations, Status::kInvalidInput,
                     Status::kNumericalFailure}) {
      csv << ',' << r.status_count[static_cast<int>(s)];
    }
    csv << ',' << r.mean_error << ',' << r.max_error << ',' << r.mean_effort << ',' << r.bound_violations << ','
        << r.mean_iterations << ',' << r.max_iterations << ',' << r.latency_p50_us << ',' << r.latency_p99_us
        << ',' << r.latency_max_us << '\n';
  }
  return csv.str();
}

std::string ComparisonSummaryTable(const std::vector<ComparisonRow>& rows) {
  struct Total {
    int solves = 0, exact = 0, best_effort = 0, failed = 0, violations = 0, max_iterations = 0;
    double error_sum = 0.0, max_error = 0.0, p50_max = 0.0, p99_max = 0.0;
  };
  std::map<std::tuple<std::string, std::string, std::string>, Total> totals;
  std::vector<std::tuple<std::string, std::string, std::string>> order;
  for (const ComparisonRow& r : rows) {
    const auto key = std::make_tuple(r.vehicle, r.demand_kind, r.allocator);
    if (totals.find(key) == totals.end()) order.push_back(key);
    Total& t = totals[key];
    t.solves += r.solves;
    t.exact += r.status_count[static_cast<int>(Status::kExact)];
    t.best_effort += r.status_count[static_cast<int>(Status::kBestEffort)];
    t.failed += r.solves - r.status_count[static_cast<int>(Status::kExact)] -
                r.status_count[static_cast<int>(Status::kBestEffort)];
    t.violations += r.bound_violations;
    t.max_iterations = std::max(t.max_iterations, r.max_iterations);
    t.error_sum += r.mean_error * r.solves;
    t.max_error = std::max(t.max_error, r.max_error);
    t.p50_max = std::max(t.p50_max, r.latency_p50_us);
    t.p99_max = std::max(t.p99_max, r.latency_p99_us);
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    // vehicle, then demand kind in the order attainable, boundary, unattainable, then allocator
    auto rank = [](const std::string& kind) { return kind == "attainable" ? 0 : kind == "boundary" ? 1 : 2; };
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) < std::get<0>(b);
    if (std::get<1>(a) != std::get<1>(b)) return rank(std::get<1>(a)) < rank(std::get<1>(b));
    return false;
  });
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-15s %-13s %-29s %6s %6s %6s %6s %10s %10s %5s %5s %8s %8s\n", "vehicle",
                "demands", "allocator", "solves", "exact", "best", "other", "mean_err", "max_err", "viol",
                "iter", "p50_us", "p99_us");
  out << line;
  for (const auto& key : order) {
    const Total& t = totals[key];
    std::snprintf(line, sizeof line, "%-15s %-13s %-29s %6d %6d %6d %6d %10.2e %10.2e %5d %5d %8.2f %8.2f\n",
                  std::get<0>(key).c_str(), std::get<1>(key).c_str(), std::get<2>(key).c_str(), t.solves, t.exact,
                  t.best_effort, t.failed, t.error_sum / std::max(1, t.solves), t.max_error, t.violations,
                  t.max_iterations, t.p50_max, t.p99_max);
    out << line;
  }
  out << "mean_err/max_err: ‖W_v(Bu−τ)‖/‖W_v(|τ|+r)‖ (r: each axis' reach) over all fault cases; viol: commands outside the faulted\n"
         "bounds (must be 0); iter: most iterations of one solve; p50/p99: worst fault case, µs, unpinned.\n";
  return out.str();
}

}  // namespace ftalloc::reference

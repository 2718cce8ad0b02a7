// Fault-tolerance margins: what a vehicle can still do under each fault case, before the fault
// happens. The engine behind `ftalloc margins`.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

struct MarginOptions {
  // Size of each healthy demand set whose attainable share is measured under every fault case.
  int demands_per_set = 200;
  std::uint64_t seed = 1;
  // Relative width at which the bisection for the pure-axis force stops: hi − lo ≤ this · hi.
  double bisection_tolerance = 1e-9;
};

// Along one axis e_i of the vehicle's allocated wrench (units of that axis: N or N·m).
struct AxisMargin {
  Axis axis = Axis::kX;
  // The support function of the attainable set A = {B_f u + stuck force : u in the faulted
  // box}: support_max = max e_iᵀτ over A, support_min = min e_iᵀτ over A. Exact: the maximum
  // is separable, each free u_j at the bound matching the sign of (B_f)_ij. The other axes are
  // whatever that command produces (not 0).
  double support_max = 0.0, support_min = 0.0;
  // The largest pure force/moment along ±e_i with every other axis at 0: pure_max = max t ≥ 0
  // with t·e_i ∈ A, pure_min = −max t ≥ 0 with −t·e_i ∈ A. A is convex, so {t : t e_i ∈ A} is
  // an interval; found by bisection on t in [0, support] with attainability decided by the
  // active-set SLS allocator (status exact ⇔ B u = τ to its scale-aware tolerance 1e-9; a miss is
  // retried with two other actuator weightings, see fault_margins.cpp). NaN
  // when τ = 0 itself is unattainable (a stuck actuator's force cannot be cancelled).
  double pure_max = 0.0, pure_min = 0.0;
};

struct FaultCaseMargins {
  std::string fault_case;  // "healthy" or the vehicle file's name for it
  // Share of the healthy vehicle's attainable demands (u* uniform in 0.9 × the healthy box)
  // and boundary demands (u* at a vertex of the healthy box) that stay attainable under this
  // fault, decided by active-set-sls (status exact). 1 for the healthy case by construction.
  double attainable_share = 0.0, boundary_share = 0.0;
  int demands_per_set = 0;
  std::vector<AxisMargin> axes;  // in the vehicle's axis order
};

struct VehicleMargins {
  std::string vehicle;
  std::vector<FaultCaseMargins> cases;  // healthy first, then the vehicle's fault cases
};

// Decides τ ∈ A = {B_f u : u in the faulted box} with an SLS allocator. Status exact is a
// certificate (a u inside the box with B u = τ to the scale-aware tolerance), so only a false
// "unattainable" is possible: when SLS's exact stage stalls on a degenerate face (seen on vertex
// demands of faulted boxes), its penalty answer misses by ~1e-7 and says best-effort.
// Attainability does not depend on the effort weights, so a small miss (≤ 1e-4 ‖τ‖) is retried
// with two other actuator weightings (1→2 and 2→1 across the actuators) before τ counts as
// unattainable.
class AttainabilityOracle {
 public:
  // `sls`: an allocator of ProblemClass kSls; `problem`: the vehicle under the fault (τ unused).
  AttainabilityOracle(std::unique_ptr<Allocator> sls, Problem problem);
  bool Attainable(const Eigen::VectorXd& tau);

 private:
  std::unique_ptr<Allocator> sls_;
  Problem problem_;
  Solution solution_;
  Eigen::VectorXd weights_[3];
};

// Uses `registry`'s "active-set-sls"; false with *error when it is missing. The physical fault
// model is used (effectiveness-aware: B·diag(f)), whatever an allocator would be told.
bool ComputeMargins(const Vehicle& vehicle, const MarginOptions& options, const Registry& registry,
                    VehicleMargins* out, std::string* error);

// The healthy demand set of `kind` (attainable or boundary) whose share ComputeMargins reports.
std::vector<Eigen::VectorXd> MarginDemands(const Vehicle& vehicle, const MarginOptions& options, DemandKind kind);

// The support function of {B u : lower ≤ u ≤ upper} in direction d: Σ_j max(cⱼ·lowerⱼ, cⱼ·upperⱼ)
// with c = Bᵀd.
double SupportFunction(const Eigen::MatrixXd& B, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                       const Eigen::VectorXd& direction);

// {"provenance", "options", "vehicles": [{"vehicle", "cases": [{"fault_case", "attainable_share",
//  "boundary_share", "demands_per_set", "axes": [{"axis", "support_max", "support_min",
//  "pure_max", "pure_min"}]}]}]}; NaN as null.
nlohmann::json MarginsToJson(const std::vector<VehicleMargins>& margins, const MarginOptions& options);
std::string MarginsTable(const std::vector<VehicleMargins>& margins);

}  // namespace ftalloc::reference

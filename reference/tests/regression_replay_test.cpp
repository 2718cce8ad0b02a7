// Replays every kept counterexample in data/regressions/ against every registered allocator:
// usable, finite and within the fault-adjusted bounds. A file kept for a defect not fixed yet
// names the allocators it still fails for in "open_defect": {"allocators": [...], "what": ...};
// for those the answer is only required not to crash, and the test says whether the defect is
// still there — remove the field with the fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"
#include "float_tolerance.h"
#include "kept_cases.h"

namespace ftalloc::reference {
namespace {

// The problems of data/regressions/<name>, which must hold `count` of them.
::testing::AssertionResult LoadKeptNamed(const std::string& name, std::size_t count, std::vector<Problem>* problems) {
  nlohmann::json value;
  const ::testing::AssertionResult loaded =
      LoadKept(std::string(FTALLOC_DATA_DIR) + "/regressions/" + name, &value, problems);
  if (!loaded) return loaded;
  if (problems->size() != count) {
    return ::testing::AssertionFailure() << name << ": " << problems->size() << " problems, expected " << count;
  }
  return ::testing::AssertionSuccess();
}

TEST(RegressionReplay, EveryKeptCaseIsUsableFiniteAndWithinBoundsForEveryAllocator) {
  const std::vector<std::string> files = RegressionFiles();
  ASSERT_FALSE(files.empty());
  for (const std::string& file : files) {
    nlohmann::json value;
    std::vector<Problem> problems;
    ASSERT_TRUE(LoadKept(file, &value, &problems));
    std::vector<std::string> open_defect;  // allocators the kept defect still affects
    for (const nlohmann::json& kept : value.is_array() ? value : nlohmann::json::array({value})) {
      if (!kept.contains("open_defect")) continue;
      for (const auto& name : kept["open_defect"].value("allocators", nlohmann::json::array())) open_defect.push_back(name);
    }
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      auto allocator = entry.create();
      const bool open = std::find(open_defect.begin(), open_defect.end(), entry.name) != open_defect.end();
      for (const Problem& p : problems) {
        EffectiveProblemBuilder faulted;
        faulted.Build(p);
        Solution s;
        allocator->allocate(p, &s);
        const std::string what = file + " / " + entry.name + ": " + std::string(s.message());
        if (open) {  // only no crash; say whether the kept defect is still there
          bool holds = s.IsUsable() && s.u.allFinite();
          for (int j = 0; holds && j < p.actuators(); ++j) {
            if (!faulted.effective().free[j]) continue;
            holds = s.u[j] >= faulted.effective().lower[j] && s.u[j] <= faulted.effective().upper[j];
          }
          std::cout << (holds ? "open defect not seen (fixed? remove open_defect): " : "open defect still present: ")
                    << what << " (" << ToString(s.status) << ")\n";
          continue;
        }
        ASSERT_TRUE(s.IsUsable()) << what;
        ASSERT_TRUE(s.u.allFinite()) << what;
        for (int j = 0; j < p.actuators(); ++j) {
          if (!faulted.effective().free[j]) continue;
          EXPECT_GE(s.u[j], faulted.effective().lower[j]) << what;
          EXPECT_LE(s.u[j], faulted.effective().upper[j]) << what;
        }
      }
    }
  }
}

// Allocators a kept file names in open_defect (not even usable) or open_exactness_defect
// (usable, but not yet exact there): reported, not failed.
std::vector<std::string> OpenAllocators(const nlohmann::json& value) {
  std::vector<std::string> open;
  for (const nlohmann::json& kept : value.is_array() ? value : nlohmann::json::array({value})) {
    for (const char* field : {"open_defect", "open_exactness_defect"}) {
      if (!kept.contains(field)) continue;
      for (const auto& name : kept[field].value("allocators", nlohmann::json::array())) open.push_back(name);
    }
  }
  return open;
}

// The exact allocators of one problem class answer every kept case alike: MIN-NORM and SLS
// solvers with the same command (the SLS answer is unique also on degenerate faces) from their
// exact stage, the WLS solvers with the same command. Cases are replayed in order through one
// instance per allocator, so warm starts carry their state along a file's sequence.
void ExpectClassAgrees(const std::vector<ProblemClass>& classes) {
  for (const std::string& file : RegressionFiles()) {
    nlohmann::json value;
    std::vector<Problem> problems;
    ASSERT_TRUE(LoadKept(file, &value, &problems));
    const std::vector<std::string> open = OpenAllocators(value);
    std::vector<std::pair<std::string, std::unique_ptr<Allocator>>> exact, single;  // double, float32
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      auto allocator = entry.create();
      const AllocatorTraits traits = allocator->traits();
      // ceres-wls is a reference with its own stopping rules (it allocates; not in this group).
      if (!traits.allocation_free) continue;
      if (std::find(classes.begin(), classes.end(), traits.solves) == classes.end()) continue;
      if (std::find(open.begin(), open.end(), entry.name) != open.end()) {
        std::cout << "open exactness defect, not compared: " << file << " / " << entry.name << "\n";
        continue;
      }
      (traits.epsilon > 1e-10 ? single : exact).emplace_back(entry.name, std::move(allocator));
    }
    if (exact.empty() || exact.size() + single.size() < 2) continue;  // nothing left to compare
    for (std::size_t k = 0; k < problems.size(); ++k) {
      const Problem& p = problems[k];
      EffectiveProblemBuilder faulted;
      faulted.Build(p);
      const Eigen::VectorXd range = (faulted.effective().upper - faulted.effective().lower).cwiseMax(1e-300);
      Solution first;
      const Status first_status = exact[0].second->allocate(p, &first);
      for (std::size_t a = 1; a < exact.size(); ++a) {
        Solution s;
        const Status status = exact[a].second->allocate(p, &s);
        const std::string what = file + " #" + std::to_string(k) + ": " + exact[a].first + " vs " + exact[0].first +
                                 ": " + std::string(s.message());
        EXPECT_EQ(status, first_status) << what;
        EXPECT_FALSE(s.diagnostics.penalty_stage) << what;
        EXPECT_LE((s.u - first.u).cwiseAbs().cwiseQuotient(range).maxCoeff(), 1e-7) << what;
      }
      EXPECT_FALSE(first.diagnostics.penalty_stage) << file << " #" << k << ": "
                                                                                << exact[0].first;
      // The float32 allocators (replayed in order too, so their warm starts follow the file's
      // sequence) against the first double one, with float's tolerances (float_tolerance.h), on
      // the cases float resolves (FloatResolvable). Most kept cases are beyond it by
      // construction (cond 1e5–1e8, near-parallel or repeated columns, bounds 1e10 apart,
      // demands unattainable by a hair): reported, not compared.
      const double condition = WeightedCondition(faulted.effective());
      const bool resolvable = FloatResolvable(faulted.effective());
      for (auto& [name, allocator] : single) {
        Solution s;
        const Status status = allocator->allocate(p, &s);
        if (!resolvable) continue;
        const std::string what = file + " #" + std::to_string(k) + ": " + name + " vs " + exact[0].first +
                                 " (kappa " + std::to_string(condition) + "): " + std::string(s.message());
        // As in float_active_set_test: the same status unless the double miss lies in the gap
        // between the tolerances (float's is 1024 ε_f); τ achieved within the sum of the two
        // declared tolerances; commands for MIN-NORM/SLS within 1024 κ ε_f of the range, not
        // for WLS (a twin split is set by the effort term, 1/γ below the demand term).
        const EffectiveProblem& e = faulted.effective();
        const double tolerance = allocator->traits().demand_tolerance + exact[0].second->traits().demand_tolerance;
        const double double_miss = e.demand_weight.cwiseProduct(first.tau_achieved - p.tau).lpNorm<Eigen::Infinity>() /
                                   (e.force_scale * e.demand_weight.maxCoeff());
        const bool between = status == Status::kExact && first_status == Status::kBestEffort && double_miss <= tolerance +
                             allocator->traits().demand_tolerance;
        if (!between) {
          EXPECT_EQ(status, first_status) << what;
        }
        EXPECT_FALSE(s.diagnostics.penalty_stage) << what;
        EXPECT_LE((s.tau_achieved - first.tau_achieved).lpNorm<Eigen::Infinity>(), tolerance * e.force_scale) << what;
        if (allocator->traits().solves != ProblemClass::kWls) {
          EXPECT_LE((s.u - first.u).cwiseAbs().cwiseQuotient(range).maxCoeff(), FloatCommandTolerance(condition)) << what;
        }
      }
      if (!single.empty() && !resolvable) {
        std::cout << "beyond float32 (kappa " << condition << ", rank or command units), float allocators not compared: " << file
                  << " #" << k << "\n";
      }
    }
  }
}

// The float MIN-NORM/SLS allocators against double on a kept file that FloatResolvable
// excludes: the same status, τ achieved within the two declared tolerances, commands within
// 1024 κ ε_f of the range (FloatCommandTolerance, κ of the B W^-1/2 that acts).
void ExpectFloatMinNormAgreesOn(const std::string& name_of_file, std::size_t problem_count) {
  std::vector<Problem> problems;
  ASSERT_TRUE(LoadKeptNamed(name_of_file, problem_count, &problems));
  for (const char* name : {"active-set-min-norm", "warm-active-set-min-norm", "active-set-sls"}) {
    auto in_double = AllAllocators().Create(name);
    auto in_float = AllAllocators().Create(std::string(name) + "-f32");
    ASSERT_NE(in_float, nullptr) << name;
    for (const Problem& p : problems) {
      EffectiveProblemBuilder faulted;
      faulted.Build(p);
      const EffectiveProblem& e = faulted.effective();
      const Eigen::VectorXd range = (e.upper - e.lower).cwiseMax(1e-300);
      Solution d, f;
      const Status double_status = in_double->allocate(p, &d);
      const Status float_status = in_float->allocate(p, &f);
      const std::string what = name_of_file + ": " + std::string(name) + "-f32: " + std::string(f.message());
      EXPECT_EQ(float_status, double_status) << what;
      const double tolerance = in_float->traits().demand_tolerance + in_double->traits().demand_tolerance;
      EXPECT_LE((f.tau_achieved - d.tau_achieved).lpNorm<Eigen::Infinity>(), tolerance * e.force_scale) << what;
      EXPECT_LE((f.u - d.u).cwiseAbs().cwiseQuotient(range).maxCoeff(), FloatCommandTolerance(WeightedCondition(e)))
          << what << "\n  float  " << f.u.transpose() << "\n  double " << d.u.transpose();
      if (f.diagnostics.penalty_stage) {
        std::cout << "open (float stage 2 fails beside d' = FLT_MIN): " << what << "\n";
      }
    }
  }
}

// data/regressions/sls_answer_depends_on_command_units.json, in float (its "comment"): actuator 1's
// inverse weight exp(1 − 1/0.00144) = 6e-302 was flushed to 0 at the float boundary, which made
// it immobile, and the float MIN-NORM/SLS answers held it at u̲ where the SLS answer has it at ū
// (stage 1 is weight-free). FloatResolvable excludes the file (B has rank 3 < 5 axes), but the
// rank loss is exact in float too (equal rows, equal columns stay equal when rounded), so the
// float allocators are compared with double here. Before the fix the commands differed by the
// whole range of u_1. The float answer comes from the penalty stage (stage 2 fails beside
// d' = FLT_MIN): reported.
TEST(RegressionReplay, FloatSlsMovesAnActuatorOfTinyInverseWeightAsDoubleDoes) {
  ExpectFloatMinNormAgreesOn("sls_answer_depends_on_command_units.json", 2);
}

// data/regressions/sls_f32_attained_closest_point_rejected_on_rounding.json (its "notes"): an
// attainable demand that float MIN-NORM/SLS declared unattainable (best-effort, τ off by 3.7e-3)
// in the duplicated problem, because the closest-attainable polish checked ν's float rounding
// for a direction. FloatResolvable excludes it (an inverse weight of 1e-301 beside 1); κ is 1.
TEST(RegressionReplay, FloatSlsMeetsADemandItsFreeColumnsSpan) {
  ExpectFloatMinNormAgreesOn("sls_f32_attained_closest_point_rejected_on_rounding.json", 2);
}

// data/regressions/min_norm_stage_two_cap_duplicated_column_cond_1e8.json: an interior
// (attainable) demand on a 4×8 B of condition 1e8 (#0) and the same problem with actuator 3
// duplicated under split bounds (#1). Every double MIN-NORM/SLS solver meets both, with the same
// τ achieved; before stage 2's cap became 2n + 4 the duplicated one stopped after n + 4 = 13 of
// the 14 changes it needs and was answered best-effort.
TEST(RegressionReplay, MinNormMeetsAnInteriorDemandWithADuplicatedColumn) {
  std::vector<Problem> problems;
  ASSERT_TRUE(LoadKeptNamed("min_norm_stage_two_cap_duplicated_column_cond_1e8.json", 2, &problems));
  for (const char* name : {"active-set-min-norm", "warm-active-set-min-norm", "active-set-sls"}) {
    Solution original, duplicated;
    EXPECT_EQ(AllAllocators().Create(name)->allocate(problems[0], &original), Status::kExact) << name;
    EXPECT_EQ(AllAllocators().Create(name)->allocate(problems[1], &duplicated), Status::kExact)
        << name << ": " << duplicated.message();
    EffectiveProblemBuilder faulted;
    faulted.Build(problems[0]);
    EXPECT_LE((duplicated.tau_achieved - original.tau_achieved).lpNorm<Eigen::Infinity>(),
              2e-9 * faulted.effective().force_scale)
        << name;
  }
}

// Warm MIN-NORM resuming from an answer whose stage 2 ran on a face reduction: the actuators the
// reduction pinned resume held at their bounds. Free there, on the vertex demand that follows
// (τ = B·that answer, cond 1e8), stage 2 moved them off the vertex and stopped 3e-10 of the range
// from it, where cold meets it exactly.
TEST(RegressionReplay, WarmMinNormMeetsAVertexDemandAfterAFaceReduction) {
  std::vector<Problem> problems;
  ASSERT_TRUE(LoadKeptNamed("warm_min_norm_resumes_face_pinned_actuators_free_off_vertex.json", 5, &problems));
  auto warm = AllAllocators().Create("warm-active-set-min-norm");
  Solution resumed, cold;
  for (const Problem& p : problems) warm->allocate(p, &resumed);
  EXPECT_EQ(AllAllocators().Create("active-set-min-norm")->allocate(problems.back(), &cold), Status::kExact);
  EffectiveProblemBuilder faulted;
  faulted.Build(problems.back());
  const Eigen::VectorXd range = (faulted.effective().upper - faulted.effective().lower).cwiseMax(1e-300);
  EXPECT_LE((resumed.u - cold.u).cwiseAbs().cwiseQuotient(range).maxCoeff(), 1e-12)
      << "warm " << resumed.u.transpose() << "\ncold " << cold.u.transpose();
}

// Every double warm-starting allocator, having solved a kept file's problems in order, re-solves
// the last one unchanged in 0 working-set changes (issue 3: "re-solving an unchanged problem
// with warm start takes 0 iterations"). The SLS stage 2 had retried a face reduction it had
// found wrong for that very τ* (data/regressions/warm_sls_resolve_repeats_misjudged_face_reduction.json).
// Allocators a file names as open (open_defect, open_exactness_defect) are reported, not judged:
// on the two such files the penalty stage answers, and a re-solve runs stage 2 again.
TEST(RegressionReplay, WarmReSolveOfTheLastKeptProblemTakesNoChanges) {
  for (const std::string& file : RegressionFiles()) {
    nlohmann::json value;
    std::vector<Problem> problems;
    ASSERT_TRUE(LoadKept(file, &value, &problems));
    const std::vector<std::string> open = OpenAllocators(value);
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      auto allocator = entry.create();
      const AllocatorTraits traits = allocator->traits();
      if (!traits.warm_start || traits.epsilon > 1e-10) continue;
      if (std::find(open.begin(), open.end(), entry.name) != open.end()) {
        std::cout << "open defect, re-solve not judged: " << file << " / " << entry.name << "\n";
        continue;
      }
      Solution s;
      Status status = Status::kNotRun;
      for (const Problem& p : problems) status = allocator->allocate(p, &s);
      if (status != Status::kExact && status != Status::kBestEffort) continue;  // nothing converged to resume
      const Eigen::VectorXd previous = s.u;
      allocator->allocate(problems.back(), &s);
      EXPECT_EQ(s.iterations, 0) << file << ": " << entry.name << ": " << s.message();
      EXPECT_EQ(s.u, previous) << file << ": " << entry.name;
    }
  }
}

// The paper's two-stage method (double) corrects the clipped pseudo-inverse by an SLS QP whose
// exact stage answers every kept case: its penalty stage is a fallback, not an answer. With the
// light actuators' d ~ 1e-302 after normalising by the largest, scaling B by 2^-20 had made
// stage 2's λ overflow (data/regressions/pinv_qp_light_actuator_multiplier_overflows_when_scaled.json).
TEST(RegressionReplay, PaperTwoStageCorrectionComesFromTheExactStageOnEveryKeptCase) {
  for (const std::string& file : RegressionFiles()) {
    nlohmann::json value;
    std::vector<Problem> problems;
    ASSERT_TRUE(LoadKept(file, &value, &problems));
    const std::vector<std::string> open = OpenAllocators(value);
    if (std::find(open.begin(), open.end(), "pseudo-inverse-qp") != open.end()) continue;
    auto allocator = AllAllocators().Create("pseudo-inverse-qp");
    ASSERT_NE(allocator, nullptr);
    for (std::size_t k = 0; k < problems.size(); ++k) {
      Solution s;
      allocator->allocate(problems[k], &s);
      EXPECT_FALSE(s.diagnostics.penalty_stage)
          << file << " #" << k << ": " << s.message();
    }
  }
}

// T inside the box misses τ on a B of condition 1e8: along a direction eq. 37 dropped, or by the
// rounding of its Gram system where it kept one. It was taken uncorrected, 1.66e-9 and 0.84e-9 of
// the force scale off (accepted by the weighted demand test), where the correction of eqs. 39–42
// meets τ to rounding (data/regressions/pinv_qp_rank_dropped_direction_left_unmet.json,
// pinv_qp_gram_rounding_left_unmet.json).
TEST(RegressionReplay, PaperTwoStageClosesWhatAnIllConditionedPseudoInverseMisses) {
  for (const char* name : {"pinv_qp_rank_dropped_direction_left_unmet.json", "pinv_qp_gram_rounding_left_unmet.json"}) {
    std::vector<Problem> problems;
    ASSERT_TRUE(LoadKeptNamed(name, 1, &problems));
    Solution s;
    EXPECT_EQ(AllAllocators().Create("pseudo-inverse-qp")->allocate(problems[0], &s), Status::kExact)
        << name << ": " << s.message();
    EffectiveProblemBuilder faulted;
    faulted.Build(problems[0]);
    EXPECT_LE((s.tau_achieved - problems[0].tau).lpNorm<Eigen::Infinity>(), 1e-12 * faulted.effective().force_scale)
        << name << ": " << s.message();
  }
}

// A vertex demand on a 5×5 B of condition 201, in two actuator orders: the eigen-based B⁺ of
// pseudo-inverse and weighted-pseudo-inverse is accurate to ε·κ² ≈ 9e-12, and in one order an
// actuator starting on its bound landed 5e-14 outside it, which ShortenIntoBox's fixed 1e-12
// slack took for a real overshoot: the step shortened to 0, best-effort with no command, where
// the other order met τ (data/regressions/pinv_vertex_demand_shortened_to_nothing_in_one_actuator_order.json).
TEST(RegressionReplay, PseudoInversesMeetAVertexDemandInEveryActuatorOrder) {
  std::vector<Problem> problems;
  ASSERT_TRUE(LoadKeptNamed("pinv_vertex_demand_shortened_to_nothing_in_one_actuator_order.json", 2, &problems));
  for (const char* name : {"pseudo-inverse", "weighted-pseudo-inverse"}) {
    for (std::size_t k = 0; k < problems.size(); ++k) {
      Solution s;
      EXPECT_EQ(AllAllocators().Create(name)->allocate(problems[k], &s), Status::kExact)
          << name << " order " << k << ": " << s.message();
    }
  }
}

// A boundary demand on the paper AUV with a stuck rudder, in two actuator orders: the
// redistributed pseudo-inverse's second pass puts an actuator exactly on its bound, and rounding
// landed it outside in one order (fixed) and inside in the other (free, a third pass): float
// τ_achieved 0.62 apart (data/regressions/redistributed_f32_boundary_demand_fixes_by_actuator_order.json).
TEST(RegressionReplay, RedistributedPseudoInverseFixesTheSameActuatorsInEveryOrder) {
  std::vector<Problem> problems;
  ASSERT_TRUE(LoadKeptNamed("redistributed_f32_boundary_demand_fixes_by_actuator_order.json", 2, &problems));
  EffectiveProblemBuilder faulted;
  faulted.Build(problems[0]);
  for (const char* name : {"redistributed-pseudo-inverse", "redistributed-pseudo-inverse-f32"}) {
    const RegisteredAllocator* entry = AllAllocators().Find(name);
    ASSERT_NE(entry, nullptr) << name;
    Solution original, permuted;
    entry->create()->allocate(problems[0], &original);
    entry->create()->allocate(problems[1], &permuted);
    EXPECT_EQ(original.iterations, permuted.iterations) << name;
    EXPECT_LE((original.tau_achieved - permuted.tau_achieved).lpNorm<Eigen::Infinity>(),
              std::max(1e-9, 1024.0 * entry->traits.epsilon) * faulted.effective().force_scale)
        << name << ": " << original.message() << " / " << permuted.message();
  }
}

TEST(RegressionReplay, MinNormAndSlsSolversAgreeOnEveryKeptCase) {
  ExpectClassAgrees({ProblemClass::kMinNorm, ProblemClass::kSls});
}

TEST(RegressionReplay, WlsSolversAgreeOnEveryKeptCase) { ExpectClassAgrees({ProblemClass::kWls}); }

// Every double WLS allocator's answer on every kept case is a KKT point of the fault-adjusted
// problem, min Σ_j (u_j − u_p,j)²/d_j + Σ_i (Bu − τ)_i²/c_i with d = inverse_weight = W⁻¹ and
// c = 1/(γ w_v²) (active_set_wls_allocator.cpp), to the criterion of
// ExactAllocators.WlsReportsMultipliersThatSatisfyKkt: g_j (half the gradient, in long double)
// within 1e-9·H_jj·range_j, H_jj = 1/d_j + Σ_i b_ij²/c_i, zero inside the box, of the sign that
// holds a bound. Agreement between allocators (above) cannot see an error they share: the
// Schur form's u_F = u_p + D_F⁻¹B_Fᵀλ left g_F at 2.4× that with τ far out of reach
// (data/regressions/wls_free_commands_cancelled_far_out_of_reach.json). Actuators with d_j = 0
// or 1/d_j beyond double's range (immobile) and max-iterations answers are not judged.
TEST(RegressionReplay, WlsAnswersAreStationaryOnEveryKeptCase) {
  for (const std::string& file : RegressionFiles()) {
    nlohmann::json value;
    std::vector<Problem> problems;
    ASSERT_TRUE(LoadKept(file, &value, &problems));
    const std::vector<std::string> open = OpenAllocators(value);
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      auto allocator = entry.create();
      const AllocatorTraits traits = allocator->traits();
      if (traits.solves != ProblemClass::kWls || !traits.allocation_free || traits.epsilon > 1e-10) continue;
      if (std::find(open.begin(), open.end(), entry.name) != open.end()) continue;  // reported open
      for (std::size_t k = 0; k < problems.size(); ++k) {
        EffectiveProblemBuilder faulted;
        faulted.Build(problems[k]);
        const EffectiveProblem& e = faulted.effective();
        Solution s;
        const Status status = allocator->allocate(problems[k], &s);
        if (status != Status::kExact && status != Status::kBestEffort) continue;
        const Eigen::Index m = e.B.rows(), n = e.B.cols();
        std::vector<long double> weighted_miss(m);  // (Bu − τ)_i / c_i = γ w_v,i² (Bu − τ)_i
        for (Eigen::Index i = 0; i < m; ++i) {
          long double miss = -static_cast<long double>(e.tau[i]);
          for (Eigen::Index j = 0; j < n; ++j) miss += static_cast<long double>(e.B(i, j)) * s.u[j];
          weighted_miss[i] = miss * e.gamma * e.demand_weight[i] * e.demand_weight[i];
        }
        for (Eigen::Index j = 0; j < n; ++j) {
          const long double d = e.inverse_weight[j];
          if (!e.free[j] || !(d > 0) || !std::isfinite(static_cast<double>(1 / d)) || e.lower[j] == e.upper[j]) continue;
          long double g = (s.u[j] - static_cast<long double>(e.preferred[j])) / d, curvature = 1 / d;
          for (Eigen::Index i = 0; i < m; ++i) {
            g += static_cast<long double>(e.B(i, j)) * weighted_miss[i];
            curvature += static_cast<long double>(e.B(i, j)) * e.B(i, j) * e.gamma * e.demand_weight[i] * e.demand_weight[i];
          }
          const long double tolerance = 1e-9L * curvature * (e.upper[j] - e.lower[j]);
          const bool at_lower = s.u[j] == e.lower[j], at_upper = s.u[j] == e.upper[j];
          const std::string what = file + " #" + std::to_string(k) + ": " + entry.name + ", actuator " +
                                   std::to_string(j) + ": g " + std::to_string(static_cast<double>(g)) +
                                   ", tolerance " + std::to_string(static_cast<double>(tolerance));
          if (!at_lower && !at_upper) {
            EXPECT_LE(std::abs(static_cast<double>(g)), static_cast<double>(tolerance)) << what;  // stationary
          } else if (at_lower) {
            EXPECT_GE(static_cast<double>(g), -static_cast<double>(tolerance)) << what;  // μ̲ ≥ 0
          } else {
            EXPECT_LE(static_cast<double>(g), static_cast<double>(tolerance)) << what;  // μ̄ ≥ 0
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace ftalloc::reference

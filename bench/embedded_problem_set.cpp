// Writes the problem set the QEMU images solve and the host build's answers to it
// (embedded/README.md, "The problem set"):
//   <dir>/problem_set.inc   the problems as records (embedded/problem_record.h), hex literals
//   <dir>/host_answers.txt  every built-in allocator of ftalloc::algorithms on them, in order,
//                           one instance each, as the images run them
//   build/release/bench/embedded_problem_set <dir>
// The set: every vehicle of data/vehicles and data/vehicles/library with m ≤ 6, n ≤ 16,
// healthy and under each fault case, one demand of each kind (attainable, boundary,
// unattainable); the random cold sets of n ≤ 16 (8 demands each); the warm trajectories
// (6,8) and (6,16) and the fault trajectory (6,8) (16 consecutive demands each). Sorted by
// (m, n), stable, so that each size's first call is the only one allowed to allocate.
#include <Eigen/SVD>
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/registry.h"
#include "problem_families.h"
#include "problem_record.h"

namespace ftalloc::bench {
namespace {

struct NamedProblem {
  std::string name;  // "<set>#<demand>"
  Problem problem;
};

void AddSet(const ProblemSet& set, std::size_t demands, std::vector<NamedProblem>* out) {
  Problem p = set.problem;
  for (std::size_t k = 0; k < std::min(demands, set.demands.size()); ++k) {
    set.Apply(k, &p);
    out->push_back({set.name + "#" + std::to_string(k), p});
  }
}

std::vector<NamedProblem> ProblemList() {
  std::vector<NamedProblem> list;
  std::vector<ProblemSet> vehicles = VehicleSets(1);
  for (ProblemSet& set : LibraryVehicleSets(1)) vehicles.push_back(std::move(set));
  for (const ProblemSet& set : vehicles) {
    if (set.problem.axes() <= 6 && set.problem.actuators() <= 16) AddSet(set, 3, &list);
  }
  for (const Size& size : kRandomSizes) {
    if (size.actuators <= 16) AddSet(RandomFamily(size.axes, size.actuators, false, 8), 8, &list);
  }
  AddSet(RandomFamily(6, 8, true, 16), 16, &list);
  AddSet(RandomFamily(6, 16, true, 16), 16, &list);
  AddSet(FaultTrajectoryFamily(6, 8, 16), 16, &list);
  std::stable_sort(list.begin(), list.end(), [](const NamedProblem& a, const NamedProblem& b) {
    return std::make_pair(a.problem.axes(), a.problem.actuators()) <
           std::make_pair(b.problem.axes(), b.problem.actuators());
  });
  return list;
}

struct Scales {
  double condition;    // κ of B W^-1/2 over the free actuators (∞ when rank-deficient): two
                       // builds' answers can differ by about ε·κ^condition_power
  double force_scale;  // EffectiveProblem::force_scale, the demand comparison's unit
};

Scales ScalesOf(const Problem& problem) {
  EffectiveProblemBuilder builder;
  builder.Build(problem);
  const EffectiveProblem& e = builder.effective();
  Eigen::MatrixXd scaled(e.axes(), e.free_count);
  for (int j = 0, c = 0; j < e.actuators(); ++j) {
    if (e.free[j]) scaled.col(c++) = e.B.col(j) * std::sqrt(e.inverse_weight[j]);
  }
  if (scaled.cols() < scaled.rows() || scaled.cols() == 0) return {INFINITY, e.force_scale};
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(scaled).singularValues();
  const double smallest = sigma[sigma.size() - 1];
  return {smallest > 0.0 ? sigma[0] / smallest : INFINITY, e.force_scale};
}

// The largest finite upper − lower: the scale of a command's rounding floor.
double CommandRange(const Problem& problem) {
  double range = 0.0;
  for (Eigen::Index j = 0; j < problem.upper.size(); ++j) {
    const double width = problem.upper[j] - problem.lower[j];
    if (std::isfinite(width)) range = std::max(range, width);
  }
  return range;
}

std::string Hex(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, bits);
  return text;
}

bool WriteRecords(const std::vector<double>& records, int count, const std::string& path) {
  std::ofstream out(path);
  out << "// The problem set of the QEMU images, as records of embedded/problem_record.h.\n"
      << "// Written by bench/embedded_problem_set; do not edit.\n"
      << "inline constexpr int kProblemCount = " << count << ";\n"
      << "inline constexpr double kProblemRecords[] = {\n";
  char text[40];
  for (std::size_t k = 0; k < records.size(); ++k) {
    std::snprintf(text, sizeof text, "%a,", records[k]);
    out << (std::isnan(records[k]) ? std::string("__builtin_nan(\"\"),") : std::string(text))
        << ((k + 1) % 6 == 0 ? "\n" : " ");
  }
  out << "};\n";
  return static_cast<bool>(out);
}

// Lines `problem <k> <name> <m> <n> <κ> <force scale> <γ> <command range>`, `allocator <name>
// <class> <ε> <condition power> <allocation-free>` and `answer <name> <k> <status> u <bits…> tau <bits…>` (embedded/answers.py).
bool WriteAnswers(const std::vector<NamedProblem>& list, const std::vector<Problem>& read_back,
                  const std::string& path) {
  std::ofstream out(path);
  out << "# The host build's answers to embedded/problem_set (bench/embedded_problem_set).\n";
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Scales scales = ScalesOf(read_back[k]);
    out << "problem " << k << " " << list[k].name << " " << read_back[k].axes() << " " << read_back[k].actuators()
        << " " << scales.condition << " " << scales.force_scale << " " << read_back[k].gamma << " "
        << CommandRange(read_back[k]) << "\n";
  }
  for (const RegisteredAllocator& entry : Registry::Global().entries()) {
    out << "allocator " << entry.name << " " << ToString(entry.traits.solves) << " " << entry.traits.epsilon << " " << entry.traits.condition_power
        << " " << (entry.traits.allocation_free ? 1 : 0) << "\n";
    auto allocator = entry.create();
    Solution solution;
    for (std::size_t k = 0; k < read_back.size(); ++k) {
      const Status status = allocator->allocate(read_back[k], &solution);
      out << "answer " << entry.name << " " << k << " " << static_cast<int>(status) << " u";
      for (Eigen::Index j = 0; j < solution.u.size(); ++j) out << " " << Hex(solution.u[j]);
      out << " tau";
      for (Eigen::Index i = 0; i < solution.tau_achieved.size(); ++i) out << " " << Hex(solution.tau_achieved[i]);
      out << "\n";
    }
  }
  return static_cast<bool>(out);
}

}  // namespace
}  // namespace ftalloc::bench

int main(int argc, char** argv) {
  using namespace ftalloc;
  if (argc != 2) {
    std::cerr << "usage: embedded_problem_set <output directory>\n";
    return 2;
  }
  const std::vector<bench::NamedProblem> list = bench::ProblemList();
  std::vector<double> records;
  std::vector<Problem> read_back(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::size_t start = records.size();
    if (!embedded::AppendProblemRecord(list[k].problem, &records)) {
      std::cerr << "embedded_problem_set: " << list[k].name << " has rate limits, which records do not hold\n";
      return 1;
    }
    embedded::ReadProblemRecord(records.data() + start, &read_back[k]);
  }
  const std::string dir = argv[1];
  if (!bench::WriteRecords(records, static_cast<int>(list.size()), dir + "/problem_set.inc") ||
      !bench::WriteAnswers(list, read_back, dir + "/host_answers.txt")) {
    std::cerr << "embedded_problem_set: cannot write into " << dir << "\n";
    return 1;
  }
  std::cout << list.size() << " problems, " << records.size() << " doubles, into " << dir << "\n";
  return 0;
}

// A digest of every allocator's answers, bit for bit: the proof that a refactoring changed no
// answer. Every registered allocator runs, one instance per set and in order (warm starts as a
// control loop would see them), over the benchmark's problem sets (problem_families.h: the
// random WLS families and every vehicle × fault case) and every kept case of data/regressions/
// (each file one sequence). Per (set, allocator), the FNV-1a 64 hash of each answer's status,
// iterations, rank, unreachable axes and the bytes of u, τ_achieved and the multipliers — not
// the message, which is prose.
//   build/release/bench/answer_digest --out digest.json            record
//   build/release/bench/answer_digest --against digest.json        exit 1 naming every change
//   [--sets REGEX] only the sets whose name matches, [--allocators REGEX] likewise
// The peer solvers' allocators (-DFTALLOC_PEERS=ON, peers/) are not ftalloc's answers: left out.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"
#include "problem_families.h"
#ifdef FTALLOC_HAVE_PEERS
#include "ftalloc/peers.h"
#endif

namespace ftalloc::bench {
namespace {

class Fnv1a {
 public:
  void Add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ull;
  }
  template <typename T>
  void AddValue(const T& value) { Add(&value, sizeof value); }
  void AddVector(const Eigen::VectorXd& v) {
    AddValue(static_cast<long>(v.size()));
    Add(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
  }
  std::string Hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

void AddAnswer(const Solution& s, Fnv1a* hash) {
  hash->AddValue(static_cast<int>(s.status));
  hash->AddValue(s.iterations);
  hash->AddValue(s.rank);
  hash->AddValue(s.unreachable_axes);
  hash->AddVector(s.u);
  hash->AddVector(s.tau_achieved);
  hash->AddVector(s.demand_multiplier);
  hash->AddVector(s.bound_multiplier);
}

// A named sequence of problems, solved in order by one instance.
struct Sequence {
  std::string name;
  std::vector<Problem> problems;
};

std::vector<Sequence> BenchmarkSequences() {
  std::vector<ProblemSet> sets;
  for (const Size& size : kRandomSizes) {
    for (bool trajectory : {false, true}) sets.push_back(RandomFamily(size.axes, size.actuators, trajectory));
  }
  for (ProblemSet& set : VehicleSets()) sets.push_back(std::move(set));
  for (ProblemSet& set : LibraryVehicleSets()) sets.push_back(std::move(set));
  for (ProblemSet& set : ChangingProblemSets()) sets.push_back(std::move(set));
  std::vector<Sequence> sequences;
  for (const ProblemSet& set : sets) {
    Sequence sequence{set.name, {}};
    for (std::size_t k = 0; k < set.demands.size(); ++k) {
      sequence.problems.push_back(set.problem);
      set.Apply(k, &sequence.problems.back());
    }
    sequences.push_back(std::move(sequence));
  }
  return sequences;
}

// Every data/regressions/*.json as one sequence, "regressions/<file stem>"; false on a file
// that does not load.
bool KeptSequences(std::vector<Sequence>* sequences) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(reference::DataDirectory() + "/regressions")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& file : files) {
    nlohmann::json value;
    Sequence sequence{"regressions/" + file.stem().string(), {}};
    bool was_array = false;
    std::string error;
    if (!reference::LoadJsonFile(file.string(), &value, &error) ||
        !reference::ParseProblems(value, &sequence.problems, &was_array, &error)) {
      std::cerr << "answer_digest: " << file.string() << ": " << error << "\n";
      return false;
    }
    sequences->push_back(std::move(sequence));
  }
  return true;
}

// {"<set>|<allocator>": digest} over the selected sets and allocators.
std::map<std::string, std::string> Digests(const std::vector<Sequence>& sequences, const std::regex& set_filter,
                                           const std::regex& allocator_filter) {
  std::map<std::string, std::string> digests;
  for (const RegisteredAllocator& entry : reference::AllAllocators().entries()) {
    if (!std::regex_search(entry.name, allocator_filter)) continue;
#ifdef FTALLOC_HAVE_PEERS
    if (IsPeerAllocator(entry.name)) continue;
#endif
    for (const Sequence& sequence : sequences) {
      if (!std::regex_search(sequence.name, set_filter)) continue;
      auto allocator = entry.create();
      Solution solution;
      Fnv1a hash;
      for (const Problem& problem : sequence.problems) {
        allocator->allocate(problem, &solution);
        AddAnswer(solution, &hash);
      }
      digests[sequence.name + "|" + entry.name] = hash.Hex();
    }
  }
  return digests;
}

struct Changes {
  int changed = 0, missing = 0, added = 0;
  int total() const { return changed + missing + added; }
};

// The entries of `recorded` that `now` differs from or lacks, and those it adds, each printed.
Changes ReportChanges(const std::map<std::string, std::string>& recorded,
                      const std::map<std::string, std::string>& now) {
  Changes changes;
  for (const auto& [key, digest] : recorded) {
    const auto found = now.find(key);
    if (found == now.end()) {
      std::cout << "missing  " << key << "\n";
      ++changes.missing;
    } else if (found->second != digest) {
      std::cout << "changed  " << key << "\n";
      ++changes.changed;
    }
  }
  for (const auto& [key, digest] : now) {
    if (recorded.count(key) == 0) {
      std::cout << "new      " << key << "\n";
      ++changes.added;
    }
  }
  return changes;
}

int Run(int argc, char** argv) {
  CLI::App app{"Digest of every allocator's answers on the benchmark sets and the kept cases"};
  std::string out, against, sets = ".", allocators = ".";
  app.add_option("--out", out, "write the digest (JSON) here");
  app.add_option("--against", against, "compare with a recorded digest; exit 1 naming each change");
  app.add_option("--sets", sets, "regex: only the sets whose name matches");
  app.add_option("--allocators", allocators, "regex: only the allocators whose name matches");
  CLI11_PARSE(app, argc, argv);
  if (out.empty() && against.empty()) {
    std::cerr << "answer_digest: give --out FILE, --against FILE or both\n";
    return 2;
  }
  std::vector<Sequence> sequences = BenchmarkSequences();
  if (!KeptSequences(&sequences)) return 1;
  const std::map<std::string, std::string> digests =
      Digests(sequences, std::regex(sets), std::regex(allocators));
  Fnv1a total;
  for (const auto& [key, digest] : digests) total.Add(digest.data(), digest.size());
  if (!out.empty()) {
    const nlohmann::json record = {{"digest", total.Hex()}, {"entries", digests}};
    std::ofstream file(out);
    file << record.dump(1) << "\n";
    if (!file.flush()) {
      std::cerr << "answer_digest: cannot write " << out << "\n";
      return 1;
    }
  }
  std::cout << "digest " << total.Hex() << " over " << digests.size() << " (set, allocator) sequences\n";
  if (against.empty()) return 0;
  nlohmann::json recorded;
  std::string error;
  if (!reference::LoadJsonFile(against, &recorded, &error) || !recorded.contains("entries")) {
    std::cerr << "answer_digest: " << against << ": " << (error.empty() ? "no \"entries\"" : error) << "\n";
    return 2;
  }
  std::map<std::string, std::string> previous;
  for (const auto& [key, digest] : recorded["entries"].items()) {
    if (std::regex_search(key.substr(0, key.find('|')), std::regex(sets)) &&
        std::regex_search(key.substr(key.find('|') + 1), std::regex(allocators))) {
      previous[key] = digest.get<std::string>();
    }
  }
  const Changes changes = ReportChanges(previous, digests);
  std::cout << changes.changed << " of " << previous.size() << " recorded sequences changed, " << changes.missing
            << " missing, " << changes.added << " new\n";
  return changes.total() == 0 ? 0 : 1;
}

}  // namespace
}  // namespace ftalloc::bench

int main(int argc, char** argv) { return ftalloc::bench::Run(argc, argv); }

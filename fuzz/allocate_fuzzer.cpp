// libFuzzer target for Allocator::allocate() on raw bytes: the bytes are decoded into a Problem
// (dimensions first, then values; see ByteDecoder), and every allocator registered in
// ftalloc::algorithms (Registry::Global()) solves it twice (cold, then warm with a second τ).
// Each call must return without crashing; a rejected problem must be exactly one that
// ValidateProblem rejects; an accepted one must give a usable status, finite commands within the
// fault-adjusted bounds (rate limits included: the second call starts from the first's command), and — when the data are of moderate magnitude — a finite achieved τ.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/problem_json.h"
#include "ftalloc/registry.h"
#include "ftalloc/validation.h"

namespace {

using ftalloc::Problem;

// Reads the fuzzer's bytes as a stream; past the end every read is 0.
class ByteDecoder {
 public:
  ByteDecoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t Byte() { return position_ < size_ ? data_[position_++] : 0; }

  // A number: mostly on a grid of 1/64 in [−2, 2], sometimes a value at an edge of double
  // arithmetic, rarely 8 raw bytes (NaN, Inf, subnormals: validation must catch what it must).
  double Number() {
    const std::uint8_t kind = Byte();
    if (kind < 200) return (static_cast<int>(Byte()) * 256 + Byte() - 32768) / 8192.0;
    if (kind < 240) {
      static constexpr double kEdges[] = {0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 1e300, -1e300,
                                          std::numeric_limits<double>::min(),
                                          std::numeric_limits<double>::denorm_min(),
                                          1e-8, 1e8, 1e-150, 1e150, 0.0014, 0.00144};
      return kEdges[Byte() % (sizeof(kEdges) / sizeof(kEdges[0]))];
    }
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits = (bits << 8) | Byte();
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  }

  // An effectiveness: the fault factors that matter (failed, tiny, the overflow edge of
  // exp(1/f − 1), half, healthy) or a grid value in [0, 1].
  double Effectiveness() {
    static constexpr double kFactors[] = {0.0, 1e-300, 0.0014, 0.00144, 0.5, 1.0};
    const std::uint8_t b = Byte();
    return b < 120 ? kFactors[b % 6] : (b < 250 ? (b - 120) / 129.0 : Number());
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

void Decode(ByteDecoder& bytes, Problem* p, Eigen::VectorXd* second_tau) {
  const int m = 1 + bytes.Byte() % 7;  // 7 exceeds kMaxAxes: validation must reject it
  const int n = 1 + bytes.Byte() % 32;
  const std::uint8_t flags = bytes.Byte();
  p->B.resize(m, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) p->B(i, j) = bytes.Number();
  p->tau.resize(m);
  second_tau->resize(m);
  for (int i = 0; i < m; ++i) p->tau[i] = bytes.Number();
  for (int i = 0; i < m; ++i) (*second_tau)[i] = bytes.Number();
  p->lower.resize(n);
  p->upper.resize(n);
  for (int j = 0; j < n; ++j) {
    const double a = bytes.Number(), b = bytes.Number();
    const bool ordered = (flags & 1) == 0;  // unordered bounds probe the validation
    p->lower[j] = ordered ? std::fmin(a, b) : a;
    p->upper[j] = ordered ? std::fmax(a, b) : b;
  }
  if (flags & 2) {
    p->preferred.resize(n);
    for (int j = 0; j < n; ++j) p->preferred[j] = bytes.Number();
  }
  if (flags & 4) {
    p->actuator_weight.resize(n);
    for (int j = 0; j < n; ++j) p->actuator_weight[j] = std::fabs(bytes.Number());
  }
  if (flags & 8) {
    p->demand_weight.resize(m);
    for (int i = 0; i < m; ++i) p->demand_weight[i] = std::fabs(bytes.Number());
  }
  if (flags & 16) p->gamma = std::fabs(bytes.Number()) * 1e6;
  if (flags & 32) {
    p->health.resize(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
      ftalloc::ActuatorHealth& h = p->health[static_cast<std::size_t>(j)];
      h.effectiveness = bytes.Effectiveness();
      const std::uint8_t extra = bytes.Byte();
      if (extra % 5 == 1) h.range = (1 + bytes.Byte() % 100) / 100.0;
      if (extra % 5 == 2) h.stuck = p->lower[j] + (p->upper[j] - p->lower[j]) * (bytes.Byte() / 255.0);
    }
  }
  p->fault_model = (flags & 64) ? ftalloc::FaultModel::kWeightOnly : ftalloc::FaultModel::kEffectivenessAware;
  if (flags & 128) {  // rate limits (Problem::rate_limit): the cycle's box is position ∩ u(k−1) ± ρΔt
    const std::uint8_t rate_flags = bytes.Byte();
    p->rate_limit.resize(n);
    p->previous_command.resize(n);
    for (int j = 0; j < n; ++j) {
      const std::uint8_t kind = bytes.Byte();
      // Mostly a grid rate, sometimes unlimited, rarely raw (NaN, negative: validation's).
      p->rate_limit[j] = kind < 40 ? std::numeric_limits<double>::infinity()
                                   : (kind < 230 ? std::fabs(bytes.Number()) : bytes.Number());
      p->previous_command[j] = bytes.Number();
    }
    p->cycle_time = (rate_flags & 1) ? bytes.Number() : 0.01;  // raw: 0, negative, NaN are validation's
    if (rate_flags & 2) p->previous_command.resize(0);        // rate_limit without previous_command
  }
}

// Every nonzero number of the problem within [1e-40, 1e40] and γ ≤ 1e12: the largest product
// an allocator forms (γ w_v² b² u, about 1e212) cannot overflow, nor its smallest underflow, so
// a numerical failure or a non-finite τ_achieved is a defect.
bool Moderate(const Problem& p) {
  auto ok = [](const Eigen::VectorXd& v) {
    for (double x : v) {
      if (x != 0.0 && !(std::fabs(x) >= 1e-40 && std::fabs(x) <= 1e40)) return false;
    }
    return true;
  };
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(p.B.data(), p.B.size());
  Eigen::VectorXd finite_rates = p.rate_limit;  // +∞ means unlimited: moderate
  for (double& rate : finite_rates) rate = std::isinf(rate) ? 1.0 : rate;
  return ok(b) && ok(p.tau) && ok(p.lower) && ok(p.upper) && ok(p.preferred) && ok(p.actuator_weight) &&
         ok(p.demand_weight) && p.gamma <= 1e12 && ok(finite_rates) && ok(p.previous_command) &&
         (p.cycle_time == 0.0 || (p.cycle_time >= 1e-40 && p.cycle_time <= 1e40));
}

// The problem of the failing call, printed as a problem file (data/regressions/ format), and
// the first demand the allocator saw before it (a warm start's history).
const Problem* g_current = nullptr;
const Eigen::VectorXd* g_first_tau = nullptr;
const Eigen::VectorXd* g_first_previous_command = nullptr;

void Fail(const std::string& allocator, const char* what, const ftalloc::Solution& s) {
  std::fprintf(stderr, "allocate_fuzzer: %s: %s (status %s, message \"%s\")\n", allocator.c_str(), what,
               std::string(ftalloc::ToString(s.status)).c_str(), std::string(s.message()).c_str());
  if (g_current != nullptr) {
    std::fprintf(stderr, "problem: %s\n", ftalloc::reference::ProblemToJson(*g_current).dump().c_str());
    Problem first = *g_current;
    first.tau = *g_first_tau;
    first.previous_command = *g_first_previous_command;
    std::fprintf(stderr, "first call's problem: %s\n", ftalloc::reference::ProblemToJson(first).dump().c_str());
  }
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteDecoder bytes(data, size);
  Problem problem;
  Eigen::VectorXd second_tau;
  Decode(bytes, &problem, &second_tau);
  const Eigen::VectorXd first_tau = problem.tau;
  const Eigen::VectorXd first_previous_command = problem.previous_command;
  g_current = &problem;
  g_first_tau = &first_tau;
  g_first_previous_command = &first_previous_command;
  ftalloc::Solution check;
  const bool valid = ftalloc::ValidateProblem(problem, &check);
  ftalloc::EffectiveProblemBuilder builder;
  if (valid) builder.Build(problem);
  bool moderate = valid && Moderate(problem);
  for (const ftalloc::RegisteredAllocator& entry : ftalloc::Registry::Global().entries()) {
    auto allocator = entry.create();
    ftalloc::Solution s;
    for (int call = 0; call < 2; ++call) {
      problem.tau = call == 0 ? first_tau : second_tau;  // every allocator sees both demands
      if (call == 0) problem.previous_command = first_previous_command;
      // With rate limits the second cycle starts from the first's command, as in a control loop.
      if (call == 1 && problem.has_rate_limits() && problem.previous_command.size() == problem.actuators()) {
        problem.previous_command = s.u;
      }
      if (call == 1 && valid) {
        if (!ftalloc::ValidateProblem(problem, &check)) continue;  // the second τ may be NaN
        builder.Build(problem);
        moderate = Moderate(problem);
      }
      const ftalloc::Status status = allocator->allocate(problem, &s);
      if (!valid) {
        if (status != ftalloc::Status::kInvalidInput) Fail(entry.name, "accepted a problem ValidateProblem rejects", s);
        break;
      }
      if (call == 0) {  // the first demand was validated above; rebuild its effective problem
        builder.Build(problem);
        moderate = Moderate(problem);
      }
      if (status == ftalloc::Status::kInvalidInput) Fail(entry.name, "rejected a valid problem", s);
      if (!s.IsUsable()) {
        if (moderate) Fail(entry.name, "no usable answer to a problem of moderate magnitude", s);
        continue;
      }
      const ftalloc::EffectiveProblem& e = builder.effective();
      if (s.u.size() != problem.actuators() || !s.u.allFinite()) Fail(entry.name, "non-finite command", s);
      for (int j = 0; j < problem.actuators(); ++j) {
        const double lo = e.free[j] ? e.lower[j] : builder.removed_command()[j];
        const double hi = e.free[j] ? e.upper[j] : builder.removed_command()[j];
        if (!(s.u[j] >= lo && s.u[j] <= hi)) Fail(entry.name, "command outside the fault-adjusted bounds", s);
      }
      if (moderate && !s.tau_achieved.allFinite()) Fail(entry.name, "non-finite achieved tau", s);
    }
  }
  return 0;
}

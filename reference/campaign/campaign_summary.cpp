#include "ftalloc/reference/campaign_summary.h"

#include <cstdio>
#include <sstream>

namespace ftalloc::reference {
namespace {

constexpr const char* kDemandKinds[] = {"attainable", "boundary", "unattainable"};

int DemandKindIndex(const std::string& kind) {
  for (int i = 0; i < 3; ++i) {
    if (kind == kDemandKinds[i]) return i;
  }
  return 3;
}

}  // namespace

CampaignRecordFacts FactsOf(const nlohmann::json& record, int allocator) {
  CampaignRecordFacts facts;
  facts.allocator = allocator;
  const auto text = [&](const char* key) {
    const auto it = record.find(key);
    return it != record.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  const auto number = [&](const char* key) -> std::optional<double> {
    const auto it = record.find(key);
    if (it == record.end() || !it->is_number()) return std::nullopt;
    return it->get<double>();
  };
  facts.demand_kind = DemandKindIndex(text("demand_kind"));
  const std::string status = text("status");
  facts.status = status == "exact" ? 0 : status == "best-effort" ? 1 : 2;
  facts.relative_error = number("relative_error");
  facts.bound_violations = static_cast<int>(number("bound_violations").value_or(0.0));
  facts.latency_us = number("latency_us");
  return facts;
}

CampaignSummary::CampaignSummary(std::vector<std::string> allocators)
    : allocators_(std::move(allocators)), totals_(allocators_.size()) {}

void CampaignSummary::Add(const CampaignRecordFacts& facts) {
  ++records_;
  bound_violations_ += facts.bound_violations;
  if (facts.allocator < 0 || facts.allocator >= static_cast<int>(totals_.size())) return;
  Total& t = totals_[static_cast<std::size_t>(facts.allocator)][static_cast<std::size_t>(facts.demand_kind)];
  ++t.status[static_cast<std::size_t>(facts.status)];
  if (facts.relative_error) t.errors.Add(*facts.relative_error);
  if (facts.latency_us) t.latency.Add(*facts.latency_us);
  t.violations += facts.bound_violations;
}

std::string CampaignSummary::Table() const {
  std::ostringstream out;
  char line[320];
  std::snprintf(line, sizeof line, "%-29s %-12s %7s %7s %7s %7s %9s %9s %9s %9s %5s %8s\n", "allocator", "demands",
                "records", "exact", "best", "other", "err_p50", "err_p90", "err_p99", "err_max", "viol", "p99_us");
  out << line;
  for (std::size_t a = 0; a < allocators_.size(); ++a) {
    for (int kind = 0; kind < 3; ++kind) {
      const Total& t = totals_[a][static_cast<std::size_t>(kind)];
      const std::int64_t count = t.status[0] + t.status[1] + t.status[2];
      if (count == 0) continue;
      std::snprintf(line, sizeof line, "%-29s %-12s %7lld %7lld %7lld %7lld %9.2e %9.2e %9.2e %9.2e %5lld %8.2f\n",
                    allocators_[a].c_str(), kDemandKinds[kind], static_cast<long long>(count),
                    static_cast<long long>(t.status[0]), static_cast<long long>(t.status[1]),
                    static_cast<long long>(t.status[2]), t.errors.Quantile(0.5), t.errors.Quantile(0.9),
                    t.errors.Quantile(0.99), t.errors.max(), static_cast<long long>(t.violations),
                    t.latency.Quantile(0.99));
      out << line;
    }
  }
  out << "err: ‖W_v(Bu−τ)‖/‖W_v(|τ|+r)‖ (r: each axis' reach) per record (usable statuses; unattainable demands are 3 × a boundary one,\n"
         "most of their miss is unavoidable: active-set-sls' is the least possible); other: max-iterations, invalid-input (e.g. every actuator\n"
         "failed) or numerical-failure; viol: commands outside the faulted bounds; p99_us: wall time of one allocate() on a\n"
         "fresh allocator (cold), on a worker thread pinned to one CPU. Percentiles within 0.5 % (a quantile sketch); err_max exact.\n";
  return out.str();
}

nlohmann::json CampaignSummary::ToJson() const {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t a = 0; a < allocators_.size(); ++a) {
    for (int kind = 0; kind < 3; ++kind) {
      const Total& t = totals_[a][static_cast<std::size_t>(kind)];
      const std::int64_t count = t.status[0] + t.status[1] + t.status[2];
      if (count == 0) continue;
      rows.push_back({{"allocator", allocators_[a]}, {"demand_kind", kDemandKinds[kind]}, {"records", count},
                      {"exact", t.status[0]}, {"best_effort", t.status[1]}, {"other", t.status[2]},
                      {"error_p50", t.errors.Quantile(0.5)}, {"error_p90", t.errors.Quantile(0.9)},
                      {"error_p99", t.errors.Quantile(0.99)}, {"error_max", t.errors.max()},
                      {"bound_violations", t.violations}, {"latency_p50_us", t.latency.Quantile(0.5)},
                      {"latency_p99_us", t.latency.Quantile(0.99)}});
    }
  }
  return rows;
}

}  // namespace ftalloc::reference

#include "ftalloc/reference/campaign_shard_run.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "ftalloc/reference/pinned_latency.h"

namespace ftalloc::reference {
namespace {

// A commit at least this often: an interruption loses at most this much work.
constexpr auto kCommitInterval = std::chrono::seconds(1);
constexpr std::uint64_t kCommitBytes = 1 << 20;  // and at most this much uncompressed text

struct CaseOutput {
  std::vector<std::string> lines;
  std::vector<CampaignRecordFacts> facts;
  bool ready = false;
};

// Cases handed out in order to the workers; their outputs wait in a window of slots until the
// writer takes them in order, so memory is bounded by the window, not by the cases.
class CaseQueue {
 public:
  CaseQueue(const DoneRecords& done, int shard_index, int shard_count, std::size_t window)
      : done_(done), shard_index_(shard_index), shard_count_(shard_count), slots_(window) {}

  std::int64_t CaseOf(std::int64_t i) const { return shard_index_ + i * shard_count_; }
  bool Done(std::int64_t i) const { return done_.CaseDone(CaseOf(i)); }

  // The next local index to run, or −1 when none is left or the run stops.
  std::int64_t Claim() {
    std::unique_lock lock(mutex_);
    while (next_claim_ < done_.shard_cases() && Done(next_claim_)) ++next_claim_;
    if (next_claim_ >= done_.shard_cases() || stopped_) return -1;
    const std::int64_t i = next_claim_++;
    taken_.wait(lock, [&] { return stopped_ || i < next_write_ + static_cast<std::int64_t>(slots_.size()); });
    return stopped_ ? -1 : i;
  }
  void Put(std::int64_t i, CaseOutput output) {
    std::lock_guard lock(mutex_);
    output.ready = true;
    slots_[Slot(i)] = std::move(output);
    produced_.notify_all();
  }
  // Waits for case i's output (the writer takes the cases in order).
  CaseOutput Take(std::int64_t i) {
    std::unique_lock lock(mutex_);
    produced_.wait(lock, [&] { return slots_[Slot(i)].ready; });
    CaseOutput output = std::move(slots_[Slot(i)]);
    slots_[Slot(i)] = CaseOutput{};
    next_write_ = i + 1;
    taken_.notify_all();
    return output;
  }
  void Skip(std::int64_t i) {
    std::lock_guard lock(mutex_);
    next_write_ = i + 1;
    taken_.notify_all();
  }
  void Stop() {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    taken_.notify_all();
  }

 private:
  std::size_t Slot(std::int64_t i) const { return static_cast<std::size_t>(i) % slots_.size(); }
  const DoneRecords& done_;
  const std::int64_t shard_index_, shard_count_;
  std::mutex mutex_;
  std::condition_variable produced_, taken_;
  std::vector<CaseOutput> slots_;
  std::int64_t next_claim_ = 0, next_write_ = 0;
  bool stopped_ = false;
};

CaseOutput RunOneCase(const CampaignRunner& runner, const DoneRecords& done, std::int64_t k) {
  const std::size_t allocators = runner.options().allocators.size();
  std::vector<bool> skip(allocators);
  for (std::size_t a = 0; a < allocators; ++a) skip[a] = done.IsDone(k, static_cast<int>(a));
  CaseOutput output;
  const std::vector<nlohmann::json> records = runner.Run(k, skip);
  std::size_t r = 0;
  for (std::size_t a = 0; a < allocators && r < records.size(); ++a) {
    if (skip[a]) continue;
    output.lines.push_back(records[r].dump());
    output.facts.push_back(FactsOf(records[r], static_cast<int>(a)));
    ++r;
  }
  return output;
}

void Work(const CampaignRunner& runner, const DoneRecords& done, CaseQueue& queue, int rank,
          std::atomic<bool>* all_pinned) {
  const PinnedThread pinned(rank);
  if (!pinned.pinned()) *all_pinned = false;
  for (std::int64_t i = queue.Claim(); i >= 0; i = queue.Claim()) {
    queue.Put(i, RunOneCase(runner, done, queue.CaseOf(i)));
  }
}

}  // namespace

bool RunCampaignShard(const CampaignRunner& runner, const std::string& path, CampaignResume resume,
                      const nlohmann::json& identity, const ShardRunOptions& options, ShardRunResult* result,
                      std::string* error) {
  const bool fresh = resume.verdict != CampaignResume::Verdict::kResume;
  JsonLinesWriter out;
  if (!out.Open(path, options.compression, /*truncate=*/fresh, error)) return false;
  if (fresh && !(out.Write(CampaignHeader(identity, options.shard_index, options.shard_count).dump()) && out.Commit())) {
    if (out.Close(error)) *error = "writing " + path + " failed";
    return false;
  }
  result->written = 0;
  result->summary = std::move(resume.summary);
  const DoneRecords& done = resume.done;
  const int jobs = std::max(1, options.jobs);
  CaseQueue queue(done, options.shard_index, options.shard_count, static_cast<std::size_t>(4 * jobs));
  std::atomic<bool> all_pinned{true};
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w) {
    workers.emplace_back(Work, std::cref(runner), std::cref(done), std::ref(queue), w, &all_pinned);
  }
  const std::int64_t total = done.CasesLeft();
  std::int64_t cases_written = 0;
  auto last_commit = std::chrono::steady_clock::now();
  bool ok = true;
  for (std::int64_t i = 0; ok && i < done.shard_cases(); ++i) {
    if (queue.Done(i)) {
      queue.Skip(i);
      continue;
    }
    CaseOutput output = queue.Take(i);
    for (std::size_t r = 0; ok && r < output.lines.size(); ++r) {
      ok = out.Write(output.lines[r]);
      result->summary.Add(output.facts[r]);
    }
    result->written += static_cast<std::int64_t>(output.lines.size());
    const auto now = std::chrono::steady_clock::now();
    if (ok && (options.compression == Compression::kNone || out.uncommitted_bytes() >= kCommitBytes ||
               now - last_commit >= kCommitInterval)) {
      ok = out.Commit();
      last_commit = now;
    }
    if (options.on_case) options.on_case(++cases_written, total);
  }
  queue.Stop();
  for (std::thread& worker : workers) worker.join();
  result->pinned = all_pinned;
  std::string close_error;
  const bool closed = out.Close(&close_error);
  if (ok && closed) return true;
  *error = close_error.empty() ? "writing " + path + " failed" : close_error;
  return false;
}

}  // namespace ftalloc::reference

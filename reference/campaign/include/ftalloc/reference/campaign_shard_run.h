// Running one shard of a campaign into its file: worker threads run the cases, the calling thread
// appends their records in (case, allocator) order — so the file is the same, but for latency_us,
// whatever the number of workers — and commits them as it goes, so that an interruption loses at
// most the last second of work and a re-run resumes (campaign_file.h).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "ftalloc/reference/campaign.h"
#include "ftalloc/reference/campaign_file.h"
#include "ftalloc/reference/campaign_summary.h"
#include "ftalloc/reference/json_lines.h"

namespace ftalloc::reference {

struct ShardRunOptions {
  int shard_index = 0, shard_count = 1;
  int jobs = 1;  // worker threads, each pinned to its own CPU of the allowed set (round the set)
  Compression compression = Compression::kNone;
  // Called on the calling thread after each case written: (cases written, cases to write).
  std::function<void(std::int64_t, std::int64_t)> on_case;
};

struct ShardRunResult {
  std::int64_t written = 0;  // records this run appended
  CampaignSummary summary;   // of every record now in the file (kept and written)
  bool pinned = true;        // every worker thread was pinned
};

// Appends the records of the shard's missing (case, allocator) pairs to `path`, which `resume`
// (ResumeCampaignFile, appendable()) describes; a new file starts with CampaignHeader(identity, …).
// False with *error ("cannot write <path>: …", "writing <path> failed: …").
bool RunCampaignShard(const CampaignRunner& runner, const std::string& path, CampaignResume resume,
                      const nlohmann::json& identity, const ShardRunOptions& options, ShardRunResult* result,
                      std::string* error);

}  // namespace ftalloc::reference

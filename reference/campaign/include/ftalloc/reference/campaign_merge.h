// Merging the shard files of one campaign into one result set that cannot mix: shards of
// another campaign, of another build (unless asked) or with conflicting records are refused,
// and a merge with records missing says so in its header.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftalloc::reference {

struct CampaignMergeOptions {
  // Accept shards whose headers record another ftalloc_version or git_commit.
  bool allow_mixed_provenance = false;
};

struct MergedCampaign {
  // CampaignHeader(identity, 0, 1) plus "shard.merged_from": [{index, count, file, records,
  // provenance}] (every shard's provenance), "mixed_provenance", "complete", "missing_records"
  // and "first_missing_case" (-1 when complete).
  nlohmann::json header;
  std::vector<nlohmann::json> records;  // by case, then in the campaign's allocator order
  std::int64_t expected_records = 0;    // cases × allocators
  std::int64_t duplicates = 0;          // identical repeats dropped
  bool complete() const { return static_cast<std::int64_t>(records.size()) == expected_records; }
};

// False with *error naming the file (and the case and allocator of a conflict).
bool MergeCampaignFiles(const std::vector<std::string>& inputs, const CampaignMergeOptions& options,
                        MergedCampaign* out, std::string* error);
// The header line, then every record, to `path` through an OutputFile (complete or absent).
bool WriteMergedCampaign(const std::string& path, const MergedCampaign& merged, std::string* error);

// {"ftalloc_version", "git_commit"} of a campaign file's header: what must agree for two files'
// records to mix (a merge, or a run resuming a file).
nlohmann::json CampaignBuild(const nlohmann::json& header);
std::string DescribeCampaignBuild(const nlohmann::json& build);  // "ftalloc 0.1.0, commit 4f92d71…"

// Two records of one (case, allocator) agree: equal but for the measured latency_us.
bool SameCampaignRecord(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace ftalloc::reference

// Merging the shard files of one campaign into one file that cannot mix: shards of another
// campaign, of another build (unless asked) or with conflicting records are refused, and a merge
// with records missing says so in its header. A streaming k-way merge of the shards' (case,
// allocator)-ordered records: memory does not grow with the number of records.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/reference/campaign_summary.h"
#include "ftalloc/reference/json_lines.h"

namespace ftalloc::reference {

struct CampaignMergeOptions {
  // Accept shards whose headers record another ftalloc_version or git_commit.
  bool allow_mixed_provenance = false;
  Compression compression = Compression::kNone;  // of the merged file
};

struct MergedCampaign {
  // CampaignHeader(identity, 0, 1) plus "shard.merged_from": [{index, count, file, records,
  // provenance}] (every shard's provenance), "mixed_provenance", "complete", "missing_records"
  // and "first_missing_case" (-1 when complete).
  nlohmann::json header;
  std::int64_t records = 0;           // written, by case, then in the campaign's allocator order
  std::int64_t expected_records = 0;  // cases × allocators
  std::int64_t duplicates = 0;        // identical repeats dropped
  CampaignSummary summary;
  bool complete() const { return records == expected_records; }
};

// Merges `inputs` into `output` (the header line, then every record; complete or absent: written
// to a temporary file and renamed). False with *error naming the file (and the case and
// allocator of a conflict); `output` is then left as it was.
bool MergeCampaignFiles(const std::vector<std::string>& inputs, const std::string& output,
                        const CampaignMergeOptions& options, MergedCampaign* merged, std::string* error);

}  // namespace ftalloc::reference

#include "ftalloc/reference/campaign_merge.h"

#include <algorithm>
#include <map>

#include "ftalloc/reference/campaign.h"
#include "ftalloc/reference/campaign_file.h"
#include "ftalloc/reference/output_file.h"

namespace ftalloc::reference {
namespace {

using RecordKey = std::pair<std::int64_t, std::string>;

std::string Conflict(const std::string& file, const RecordKey& key, const std::string& other) {
  return file + ": case " + std::to_string(key.first) + ", allocator " + key.second +
         ": its record differs from the one in " + other + " (shards of different runs?)";
}

std::int64_t FirstMissingCase(const std::map<RecordKey, nlohmann::json>& records, std::int64_t cases,
                              const std::vector<std::string>& allocators) {
  for (std::int64_t k = 0; k < cases; ++k) {
    for (const std::string& name : allocators) {
      if (records.count({k, name}) == 0) return k;
    }
  }
  return -1;
}

std::vector<nlohmann::json> Sorted(std::map<RecordKey, nlohmann::json>& records,
                                   const std::vector<std::string>& allocators) {
  std::map<std::string, std::size_t> order;
  for (std::size_t a = 0; a < allocators.size(); ++a) order[allocators[a]] = a;
  std::vector<std::pair<std::pair<std::int64_t, std::size_t>, nlohmann::json*>> keyed;
  for (auto& [key, record] : records) {
    const auto rank = order.count(key.second) ? order[key.second] : allocators.size();
    keyed.push_back({{key.first, rank}, &record});
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<nlohmann::json> sorted;
  for (auto& [rank, record] : keyed) sorted.push_back(std::move(*record));
  return sorted;
}

}  // namespace

nlohmann::json CampaignBuild(const nlohmann::json& header) {
  const nlohmann::json provenance = header.contains("provenance") && header["provenance"].is_object()
                                        ? header["provenance"]
                                        : nlohmann::json::object();
  const auto text = [&](const char* key) {
    return provenance.contains(key) && provenance[key].is_string() ? provenance[key].get<std::string>() : "unknown";
  };
  return {{"ftalloc_version", text("ftalloc_version")}, {"git_commit", text("git_commit")}};
}

std::string DescribeCampaignBuild(const nlohmann::json& build) {
  return "ftalloc " + build["ftalloc_version"].get<std::string>() + ", commit " + build["git_commit"].get<std::string>();
}

bool SameCampaignRecord(const nlohmann::json& a, const nlohmann::json& b) {
  nlohmann::json x = a, y = b;
  x.erase("latency_us");
  y.erase("latency_us");
  return x == y;
}

bool MergeCampaignFiles(const std::vector<std::string>& inputs, const CampaignMergeOptions& options,
                        MergedCampaign* out, std::string* error) {
  nlohmann::json identity, first_build, shards = nlohmann::json::array();
  std::map<RecordKey, nlohmann::json> records;
  std::map<RecordKey, std::string> record_file;
  bool mixed = false;
  *out = MergedCampaign{};
  for (const std::string& input : inputs) {
    CampaignFile file;
    if (!ReadCampaignFile(input, &file, error)) return false;
    const nlohmann::json build = CampaignBuild(file.header);
    if (identity.is_null()) {
      identity = file.header["campaign"];
      first_build = build;
    } else if (file.header["campaign"] != identity) {
      *error = input + " belongs to a different campaign than " + inputs.front() +
               " (the headers' seed, cases, allocators, fault model or vehicles differ)";
      return false;
    } else if (build != first_build) {
      if (!options.allow_mixed_provenance) {
        *error = input + " was written by " + DescribeCampaignBuild(build) + ", " + inputs.front() + " by " +
                 DescribeCampaignBuild(first_build) + " (--allow-mixed-provenance merges them, recording both)";
        return false;
      }
      mixed = true;
    }
    nlohmann::json shard = file.header["shard"];
    shard["file"] = input;
    shard["records"] = file.records.size();
    shard["provenance"] = file.header.contains("provenance") ? file.header["provenance"] : nlohmann::json();
    shards.push_back(std::move(shard));
    out->duplicates += file.duplicates;
    const auto& allocators = identity["allocators"];
    for (auto& [key, record] : file.records) {
      if (key.first < 0 || key.first >= identity["cases"].get<std::int64_t>() ||
          std::find(allocators.begin(), allocators.end(), key.second) == allocators.end()) {
        *error = input + ": case " + std::to_string(key.first) + ", allocator " + key.second +
                 ": not a record of the campaign its header describes";
        return false;
      }
      const auto [it, inserted] = records.try_emplace(key, std::move(record));  // moves only when inserted
      if (inserted) {
        record_file[key] = input;
      } else if (!SameCampaignRecord(it->second, record)) {
        return *error = Conflict(input, key, record_file[key]), false;
      } else {
        ++out->duplicates;
      }
    }
  }
  const auto allocators = identity["allocators"].get<std::vector<std::string>>();
  const auto cases = identity["cases"].get<std::int64_t>();
  out->expected_records = cases * static_cast<std::int64_t>(allocators.size());
  out->header = CampaignHeader(identity, 0, 1);
  out->header["shard"]["merged_from"] = std::move(shards);
  out->header["mixed_provenance"] = mixed;
  const std::int64_t missing = out->expected_records - static_cast<std::int64_t>(records.size());
  out->header["complete"] = missing == 0;
  out->header["missing_records"] = missing;
  out->header["first_missing_case"] = missing == 0 ? -1 : FirstMissingCase(records, cases, allocators);
  out->records = Sorted(records, allocators);
  return true;
}

bool WriteMergedCampaign(const std::string& path, const MergedCampaign& merged, std::string* error) {
  OutputFile out(path);
  out.stream() << merged.header.dump() << '\n';
  for (const nlohmann::json& record : merged.records) out.stream() << record.dump() << '\n';
  return out.Commit(error);
}

}  // namespace ftalloc::reference

#include "ftalloc/reference/campaign_merge.h"

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <queue>

#include "ftalloc/reference/campaign.h"
#include "ftalloc/reference/campaign_file.h"

namespace ftalloc::reference {
namespace {

constexpr std::uint64_t kCommitBytes = 1 << 20;  // zstd frames of about this much text

// Every input open, with its current record; all of one campaign and (unless allowed) one build.
struct Inputs {
  std::vector<std::unique_ptr<CampaignFileReader>> readers;
  std::vector<CampaignRecord> current;
  std::vector<bool> live;
  bool mixed = false;
};

bool OpenInputs(const std::vector<std::string>& paths, const CampaignMergeOptions& options, Inputs* in,
                std::string* error) {
  for (const std::string& path : paths) {
    auto reader = std::make_unique<CampaignFileReader>();
    if (!reader->Open(path, error)) return false;
    if (!in->readers.empty()) {
      const CampaignFileReader& first = *in->readers.front();
      const nlohmann::json build = CampaignBuild(reader->header()), first_build = CampaignBuild(first.header());
      if (reader->header()["campaign"] != first.header()["campaign"]) {
        *error = path + " belongs to a different campaign than " + first.path() +
                 " (the headers' seed, cases, allocators, fault model or vehicles differ)";
        return false;
      }
      if (build != first_build && !options.allow_mixed_provenance) {
        *error = path + " was written by " + DescribeCampaignBuild(build) + ", " + first.path() + " by " +
                 DescribeCampaignBuild(first_build) + " (--allow-mixed-provenance merges them, recording both)";
        return false;
      }
      in->mixed = in->mixed || build != first_build;
    }
    in->readers.push_back(std::move(reader));
  }
  in->current.resize(in->readers.size());
  in->live.assign(in->readers.size(), false);
  for (std::size_t i = 0; i < in->readers.size(); ++i) {
    in->live[i] = in->readers[i]->Next(&in->current[i], error);
    if (!error->empty()) return false;
  }
  return true;
}

using Key = std::pair<std::int64_t, int>;  // (case, allocator index)

// The first (case, allocator) after `key` in the campaign's order.
Key Following(const Key& key, int allocators) {
  return key.second + 1 < allocators ? Key{key.first, key.second + 1} : Key{key.first + 1, 0};
}

std::string Conflict(const CampaignFileReader& file, const CampaignRecord& record, const std::string& other) {
  return file.path() + ": case " + std::to_string(record.case_index) + ", allocator " +
         file.allocators()[static_cast<std::size_t>(record.allocator)] + ": its record differs from the one in " +
         other + " (shards of different runs?)";
}

// Writes every record once, in order, to `body`; fills merged's counts and summary.
bool MergeRecords(Inputs& in, JsonLinesWriter& body, MergedCampaign* merged, std::int64_t* first_missing,
                  std::string* error) {
  const int allocators = static_cast<int>(in.readers.front()->allocators().size());
  using Entry = std::pair<Key, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (std::size_t i = 0; i < in.readers.size(); ++i) {
    if (in.live[i]) heap.push({{in.current[i].case_index, in.current[i].allocator}, i});
  }
  Key expected{0, 0};
  *first_missing = -1;
  std::vector<std::size_t> same;  // the inputs whose current record has the smallest key
  while (!heap.empty()) {
    const Key key = heap.top().first;
    if (key != expected && *first_missing < 0) *first_missing = expected.first;
    same.clear();
    while (!heap.empty() && heap.top().first == key) {
      same.push_back(heap.top().second);
      heap.pop();
    }
    const CampaignRecord& chosen = in.current[same.front()];
    for (std::size_t s = 1; s < same.size(); ++s) {
      const CampaignRecord& other = in.current[same[s]];
      if (!SameCampaignRecord(other.value, chosen.value)) {
        return *error = Conflict(*in.readers[same[s]], other, in.readers[same.front()]->path()), false;
      }
      ++merged->duplicates;
    }
    if (!body.Write(chosen.line) || (body.uncommitted_bytes() >= kCommitBytes && !body.Commit())) {
      return *error = "writing the merged records failed", false;
    }
    merged->summary.Add(FactsOf(chosen.value, chosen.allocator));
    ++merged->records;
    expected = Following(key, allocators);
    for (const std::size_t i : same) {
      in.live[i] = in.readers[i]->Next(&in.current[i], error);
      if (!error->empty()) return false;
      if (in.live[i]) heap.push({{in.current[i].case_index, in.current[i].allocator}, i});
    }
  }
  if (merged->records < merged->expected_records && *first_missing < 0) *first_missing = expected.first;
  return true;
}

nlohmann::json MergedHeader(const Inputs& in, std::int64_t missing, std::int64_t first_missing) {
  nlohmann::json shards = nlohmann::json::array();
  for (const auto& reader : in.readers) {
    nlohmann::json shard = reader->header().value("shard", nlohmann::json::object());
    shard["file"] = reader->path();
    shard["records"] = reader->records();
    shard["provenance"] = reader->header().value("provenance", nlohmann::json());
    shards.push_back(std::move(shard));
  }
  nlohmann::json header = CampaignHeader(in.readers.front()->header()["campaign"], 0, 1);
  header["shard"]["merged_from"] = std::move(shards);
  header["mixed_provenance"] = in.mixed;
  header["complete"] = missing == 0;
  header["missing_records"] = missing;
  header["first_missing_case"] = missing == 0 ? -1 : first_missing;
  return header;
}

// Removes its files unless released.
struct TemporaryFiles {
  std::vector<std::string> paths;
  ~TemporaryFiles() {
    std::error_code ignored;
    for (const std::string& path : paths) std::filesystem::remove(path, ignored);
  }
};

}  // namespace

bool MergeCampaignFiles(const std::vector<std::string>& inputs, const std::string& output,
                        const CampaignMergeOptions& options, MergedCampaign* merged, std::string* error) {
  *merged = MergedCampaign{};
  error->clear();
  Inputs in;
  if (inputs.empty()) return *error = "no shard files", false;
  if (!OpenInputs(inputs, options, &in, error)) return false;
  const CampaignFileReader& first = *in.readers.front();
  merged->expected_records = first.cases() * static_cast<std::int64_t>(first.allocators().size());
  merged->summary = CampaignSummary(first.allocators());
  std::error_code fs_error;
  if (std::filesystem::is_directory(output, fs_error)) return *error = "cannot write " + output + ": is a directory", false;
  const std::string stem = output + "." + std::to_string(getpid());
  TemporaryFiles temporary{{stem + ".records.partial", stem + ".partial"}};
  const std::string& records_path = temporary.paths[0];
  const std::string& whole_path = temporary.paths[1];
  JsonLinesWriter body;
  if (!body.Open(records_path, options.compression, true, error)) return false;
  std::int64_t first_missing = -1;
  if (!MergeRecords(in, body, merged, &first_missing, error)) return false;
  if (!body.Close(error)) return false;
  for (const auto& reader : in.readers) merged->duplicates += reader->duplicates();
  merged->header = MergedHeader(in, merged->expected_records - merged->records, first_missing);
  JsonLinesWriter whole;
  if (!whole.Open(whole_path, options.compression, true, error) || !whole.Write(merged->header.dump()) ||
      !whole.Close(error) || !AppendFileBytes(records_path, whole_path, error)) {
    if (error->empty()) *error = "cannot write " + output;
    return false;
  }
  std::filesystem::rename(whole_path, output, fs_error);
  if (fs_error) return *error = "cannot write " + output + ": " + fs_error.message(), false;
  temporary.paths.pop_back();  // renamed
  return true;
}

}  // namespace ftalloc::reference

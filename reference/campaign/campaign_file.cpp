#include "ftalloc/reference/campaign_file.h"

#include <algorithm>
#include <filesystem>

#include "ftalloc/reference/campaign.h"
#include "ftalloc/reference/json_reader.h"

namespace ftalloc::reference {
namespace {

std::string RecordName(std::int64_t k, const std::string& allocator) {
  return "case " + std::to_string(k) + ", allocator " + allocator;
}

bool ValidHeader(const nlohmann::json& header) {
  if (!header.is_object() || header.value("type", "") != "header" || !header.contains("campaign")) return false;
  const nlohmann::json& campaign = header["campaign"];
  if (!campaign.is_object() || !campaign.contains("cases") || !campaign["cases"].is_number_integer() ||
      !campaign.contains("allocators") || !campaign["allocators"].is_array()) {
    return false;
  }
  for (const nlohmann::json& name : campaign["allocators"]) {
    if (!name.is_string()) return false;
  }
  return true;
}

}  // namespace

bool CampaignFileReader::Open(const std::string& path, std::string* error) {
  path_ = path;
  if (!lines_.Open(path, error)) return false;
  std::string line;
  if (!lines_.Next(&line)) {
    *error = !lines_.error().empty() ? lines_.error() : path + ": empty (no campaign header)";
    return false;
  }
  std::string reason;
  if (!ParseJsonText(line, path + ":1", &header_, &reason) || !ValidHeader(header_)) {
    *error = path + ": the first line is not an ftalloc campaign header";
    return false;
  }
  allocators_ = header_["campaign"]["allocators"].get<std::vector<std::string>>();
  cases_ = header_["campaign"]["cases"].get<std::int64_t>();
  return true;
}

bool CampaignFileReader::Next(CampaignRecord* record, std::string* error) {
  error->clear();
  std::string line;
  while (lines_.Next(&line)) {
    const std::string where = path_ + ":" + std::to_string(lines_.line_number());
    nlohmann::json value;
    std::string reason;
    if (!ParseJsonText(line, where, &value, &reason)) return *error = where + ": not a JSON record (" + reason + ")", false;
    if (!value.is_object() || value.value("type", "") != "case" || !value["case"].is_number_integer() ||
        !value["allocator"].is_string()) {
      return *error = where + ": not a campaign case record", false;
    }
    const std::int64_t k = value["case"].get<std::int64_t>();
    const std::string name = value["allocator"].get<std::string>();
    const auto found = std::find(allocators_.begin(), allocators_.end(), name);
    if (k < 0 || k >= cases_ || found == allocators_.end()) {
      return *error = where + ": " + RecordName(k, name) + ": not a record of the campaign its header describes", false;
    }
    const int allocator = static_cast<int>(found - allocators_.begin());
    const auto key = std::make_pair(k, allocator);
    if (key == previous_key_) {
      if (!SameCampaignRecord(nlohmann::json::parse(previous_line_), value)) {
        return *error = where + ": " + RecordName(k, name) + ": a second record that differs from the first", false;
      }
      ++duplicates_;
      continue;
    }
    if (key < previous_key_) {
      return *error = where + ": " + RecordName(k, name) + " after " +
                      RecordName(previous_key_.first, allocators_[static_cast<std::size_t>(previous_key_.second)]) +
                      ": records out of (case, allocator) order, as ftalloc never writes them (an edited or "
                      "concatenated file?)",
             false;
    }
    previous_key_ = key;
    previous_line_ = line;
    ++records_;
    record->case_index = k;
    record->allocator = allocator;
    record->value = std::move(value);
    record->line = std::move(line);
    return true;
  }
  *error = lines_.error();
  return false;
}

namespace {

using Verdict = CampaignResume::Verdict;

// Reads every record of an open file into resume's index and summary.
bool IndexRecords(CampaignFileReader& reader, int shard_index, int shard_count, CampaignResume* resume) {
  resume->done = DoneRecords(reader.cases(), shard_index, shard_count, static_cast<int>(reader.allocators().size()));
  resume->summary = CampaignSummary(reader.allocators());
  CampaignRecord record;
  while (reader.Next(&record, &resume->detail)) {
    if (!resume->done.Mark(record.case_index, record.allocator)) {
      resume->detail = reader.path() + ": case " + std::to_string(record.case_index) + " is not one of shard " +
                       std::to_string(shard_index) + "/" + std::to_string(shard_count) + "'s";
      return false;
    }
    resume->summary.Add(FactsOf(record.value, record.allocator));
  }
  return resume->detail.empty();
}

}  // namespace

CampaignResume ResumeCampaignFile(const std::string& path, const nlohmann::json& identity, int shard_index,
                                  int shard_count, Compression compression) {
  CampaignResume resume;
  const auto allocators = identity["allocators"].get<std::vector<std::string>>();
  resume.done = DoneRecords(identity["cases"].get<std::int64_t>(), shard_index, shard_count,
                            static_cast<int>(allocators.size()));
  resume.summary = CampaignSummary(allocators);
  std::error_code fs_error;
  if (std::filesystem::is_directory(path, fs_error)) return resume.verdict = Verdict::kIsDirectory, resume;
  const bool exists = std::filesystem::exists(path, fs_error) && std::filesystem::file_size(path, fs_error) > 0 &&
                      !fs_error;
  if (!exists) return resume;
  for (int pass = 0; pass < 2; ++pass) {  // a second pass after cutting a truncated end off
    CampaignFileReader reader;
    if (!reader.Open(path, &resume.detail)) return resume.verdict = Verdict::kUnreadable, resume;
    const nlohmann::json& header = reader.header();
    if (header["campaign"] != identity ||
        header.value("shard", nlohmann::json()) != nlohmann::json({{"index", shard_index}, {"count", shard_count}})) {
      return resume.verdict = Verdict::kOtherCampaignOrShard, resume;
    }
    const nlohmann::json build = CampaignBuild(CampaignHeader(identity, 0, 1));
    if (CampaignBuild(header) != build) {
      resume.detail = DescribeCampaignBuild(CampaignBuild(header));
      resume.this_build = DescribeCampaignBuild(build);
      return resume.verdict = Verdict::kOtherBuild, resume;
    }
    if (reader.compression() != compression) {
      resume.detail = CompressionName(reader.compression());
      return resume.verdict = Verdict::kOtherCompression, resume;
    }
    if (!IndexRecords(reader, shard_index, shard_count, &resume)) return resume.verdict = Verdict::kUnreadable, resume;
    if (!reader.truncated_last_line()) break;
    resume.truncated_last_line = true;
    std::filesystem::resize_file(path, reader.committed_bytes(), fs_error);
    if (fs_error) return resume.detail = fs_error.message(), resume.verdict = Verdict::kCannotCut, resume;
  }
  resume.verdict = Verdict::kResume;
  return resume;
}

bool SummariseCampaignFile(const std::string& path, nlohmann::json* header, CampaignSummary* summary,
                           std::string* error) {
  CampaignFileReader reader;
  if (!reader.Open(path, error)) return false;
  *header = reader.header();
  *summary = CampaignSummary(reader.allocators());
  CampaignRecord record;
  while (reader.Next(&record, error)) summary->Add(FactsOf(record.value, record.allocator));
  return error->empty();
}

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
  if (a.size() - a.count("latency_us") != b.size() - b.count("latency_us")) return false;
  for (auto it = a.begin(); it != a.end(); ++it) {
    if (it.key() == "latency_us") continue;
    const auto other = b.find(it.key());
    if (other == b.end() || *other != *it) return false;
  }
  return true;
}

}  // namespace ftalloc::reference

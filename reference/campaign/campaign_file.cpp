#include "ftalloc/reference/campaign_file.h"

#include <filesystem>
#include <iterator>

#include "ftalloc/reference/campaign_merge.h"
#include "ftalloc/reference/json_reader.h"

namespace ftalloc::reference {

bool ReadCampaignFile(const std::string& path, CampaignFile* out, std::string* error) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    *error = path + ": cannot open";
    return false;
  }
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  *out = CampaignFile{};
  std::size_t begin = 0;
  int line_number = 0;
  while (begin < text.size()) {
    const std::size_t newline = text.find('\n', begin);
    const bool complete = newline != std::string::npos;
    const std::string line = text.substr(begin, complete ? newline - begin : std::string::npos);
    ++line_number;
    const std::size_t next = complete ? newline + 1 : text.size();
    const bool last = next >= text.size();
    nlohmann::json value;
    std::string reason;
    const std::string where = path + ":" + std::to_string(line_number);
    const bool parsed = ParseJsonText(line, where, &value, &reason);
    if (!parsed || !complete) {
      if (last) {  // an interrupted write: dropped, and a resumed run cuts it off
        out->truncated_last_line = true;
        break;
      }
      *error = where + ": not a JSON record" + (parsed ? "" : " (" + reason + ")");
      return false;
    }
    if (line_number == 1) {
      if (!value.is_object() || value.value("type", "") != "header" || !value.contains("campaign")) {
        *error = path + ": the first line is not an ftalloc campaign header";
        return false;
      }
      out->header = std::move(value);
    } else {
      if (!value.is_object() || value.value("type", "") != "case" || !value["case"].is_number_integer() ||
          !value["allocator"].is_string()) {
        *error = path + ":" + std::to_string(line_number) + ": not a campaign case record";
        return false;
      }
      auto key = std::make_pair(value["case"].get<std::int64_t>(), value["allocator"].get<std::string>());
      const auto [it, inserted] = out->records.try_emplace(key, std::move(value));  // moves only when inserted
      if (!inserted && !SameCampaignRecord(it->second, value)) {
        *error = path + ":" + std::to_string(line_number) + ": case " + std::to_string(key.first) + ", allocator " +
                 key.second + ": a second record that differs from the first";
        return false;
      }
      if (!inserted) ++out->duplicates;
    }
    out->complete_bytes = next;
    begin = next;
  }
  if (out->header.is_null()) {
    *error = path + ": empty (no campaign header)";
    return false;
  }
  return true;
}

CampaignResume ResumeCampaignFile(const std::string& path, const nlohmann::json& identity, int shard_index,
                                  int shard_count) {
  using Verdict = CampaignResume::Verdict;
  CampaignResume resume;
  std::error_code fs_error;
  if (std::filesystem::is_directory(path, fs_error)) return resume.verdict = Verdict::kIsDirectory, resume;
  const bool resuming = std::filesystem::exists(path, fs_error) && std::filesystem::file_size(path, fs_error) > 0 &&
                        !fs_error;
  if (!resuming) return resume;
  CampaignFile& existing = resume.existing;
  if (!ReadCampaignFile(path, &existing, &resume.detail)) return resume.verdict = Verdict::kUnreadable, resume;
  if (existing.header["campaign"].dump() != identity.dump() ||
      existing.header["shard"].dump() != nlohmann::json({{"index", shard_index}, {"count", shard_count}}).dump()) {
    return resume.verdict = Verdict::kOtherCampaignOrShard, resume;
  }
  const nlohmann::json build = CampaignBuild(CampaignHeader(identity, 0, 1));
  if (CampaignBuild(existing.header) != build) {
    resume.detail = DescribeCampaignBuild(CampaignBuild(existing.header));
    resume.this_build = DescribeCampaignBuild(build);
    return resume.verdict = Verdict::kOtherBuild, resume;
  }
  if (existing.truncated_last_line) {
    std::filesystem::resize_file(path, existing.complete_bytes, fs_error);
    if (fs_error) return resume.detail = fs_error.message(), resume.verdict = Verdict::kCannotCut, resume;
  }
  resume.verdict = Verdict::kResume;
  return resume;
}

bool CampaignShardWriter::Open(const std::string& path, CampaignResume resume, const nlohmann::json& identity,
                               int shard_index, int shard_count, std::string* error) {
  path_ = path;
  existing_ = std::move(resume.existing);
  shard_index_ = shard_index;
  shard_count_ = shard_count;
  written_ = 0;
  out_.open(path, std::ios::app | std::ios::binary);
  if (!out_) {
    *error = "cannot write " + path;
    return false;
  }
  if (resume.verdict != CampaignResume::Verdict::kResume) {
    out_ << CampaignHeader(identity, shard_index, shard_count).dump() << '\n' << std::flush;
  }
  return true;
}

std::vector<std::int64_t> CampaignShardWriter::CasesToDo(const CampaignRunner& runner) const {
  std::vector<std::int64_t> todo;
  for (std::int64_t k = shard_index_; k < runner.options().cases; k += shard_count_) {
    for (const std::string& name : runner.options().allocators) {
      if (existing_.records.count({k, name}) == 0) {
        todo.push_back(k);
        break;
      }
    }
  }
  return todo;
}

bool CampaignShardWriter::RunCase(CampaignRunner& runner, std::int64_t k, std::string* error) {
  const std::vector<std::string>& allocators = runner.options().allocators;
  skip_.resize(allocators.size());
  for (std::size_t a = 0; a < allocators.size(); ++a) skip_[a] = existing_.records.count({k, allocators[a]}) > 0;
  for (const nlohmann::json& record : runner.Run(k, skip_)) {
    out_ << record.dump() << '\n';
    ++written_;
  }
  out_.flush();  // a case is on disk before the next starts
  if (!out_) {
    *error = "writing " + path_ + " failed";
    return false;
  }
  return true;
}

bool CampaignShardWriter::Finish(std::vector<nlohmann::json>* records, int* bound_violations, std::string* error) {
  out_.close();
  CampaignFile result;
  if (!ReadCampaignFile(path_, &result, error)) return false;
  records->clear();
  *bound_violations = 0;
  for (auto& [key, record] : result.records) {
    if (record["bound_violations"].is_number()) *bound_violations += record["bound_violations"].get<int>();
    records->push_back(record);
  }
  return true;
}

}  // namespace ftalloc::reference

// A campaign's JSON Lines files (plain or zstd): read back record by record in bounded memory,
// and checked before a shard run resumes one. A file holds a header line, then its records in
// (case, allocator) order — the order ftalloc writes them in, which merge relies on.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/reference/campaign_summary.h"
#include "ftalloc/reference/done_records.h"
#include "ftalloc/reference/json_lines.h"

namespace ftalloc::reference {

struct CampaignRecord {
  std::int64_t case_index = 0;
  int allocator = 0;    // index into the header's campaign.allocators
  nlohmann::json value;
  std::string line;     // the record as read
};

class CampaignFileReader {
 public:
  // Opens `path` and reads its header, which must name the campaign's allocators and cases.
  // False with *error naming the file.
  bool Open(const std::string& path, std::string* error);
  // The next record. False at the end (*error empty) or with *error naming the file and line:
  // a line that is not a record, a case outside [0, cases), an allocator the header does not
  // list, a record before the previous one in (case, allocator) order, or a second record of
  // one (case, allocator) that differs from the first. An identical repeat (all but latency_us)
  // is skipped and counted. A last line cut off by an interruption is not a record.
  bool Next(CampaignRecord* record, std::string* error);

  const std::string& path() const { return path_; }
  const nlohmann::json& header() const { return header_; }
  const std::vector<std::string>& allocators() const { return allocators_; }
  std::int64_t cases() const { return cases_; }
  Compression compression() const { return lines_.compression(); }
  std::int64_t records() const { return records_; }
  std::int64_t duplicates() const { return duplicates_; }
  bool truncated_last_line() const { return lines_.truncated(); }
  std::uint64_t committed_bytes() const { return lines_.committed_bytes(); }

 private:
  JsonLinesReader lines_;
  std::string path_;
  nlohmann::json header_;
  std::vector<std::string> allocators_;
  std::int64_t cases_ = 0, records_ = 0, duplicates_ = 0;
  // The last record returned: its key, and its line (parsed again only to judge a repeat).
  std::pair<std::int64_t, int> previous_key_{-1, -1};
  std::string previous_line_;
};

// What a shard run finds at its output path, and whether it may append there.
struct CampaignResume {
  enum class Verdict {
    kNew,                   // no file, or an empty one: the run writes the header
    kResume,                // this campaign's, shard's and build's: its records are kept
    kIsDirectory,
    kUnreadable,            // not a campaign file (detail: the reader's error)
    kOtherCampaignOrShard,  // its header's campaign or shard differs
    kOtherBuild,            // written by another version or commit (detail: its build)
    kOtherCompression,      // compressed otherwise than asked (detail: the file's compression)
    kCannotCut,             // its truncated last line could not be cut off (detail: why)
  };
  Verdict verdict = Verdict::kNew;
  std::string detail;      // see the verdicts
  std::string this_build;  // kOtherBuild: the running build, as DescribeCampaignBuild says it
  // The shard's records already in the file (none unless kResume; a truncated end already cut
  // off) and their summary.
  DoneRecords done;
  CampaignSummary summary;
  bool truncated_last_line = false;
  bool appendable() const { return verdict == Verdict::kNew || verdict == Verdict::kResume; }
};

// Checks `path` for the shard (shard_index of shard_count) of the campaign `identity`
// (CampaignIdentity), to be written with `compression`, and when resuming cuts a truncated end
// (a half-written line or zstd frame) off the file.
CampaignResume ResumeCampaignFile(const std::string& path, const nlohmann::json& identity, int shard_index,
                                  int shard_count, Compression compression);

// Reads a campaign file (a shard or a merge, plain or zstd) through: its header and the summary
// of its records. False with *error as CampaignFileReader says.
bool SummariseCampaignFile(const std::string& path, nlohmann::json* header, CampaignSummary* summary,
                           std::string* error);

// {"ftalloc_version", "git_commit"} of a campaign file's header: what must agree for two files'
// records to mix (a merge, or a run resuming a file).
nlohmann::json CampaignBuild(const nlohmann::json& header);
std::string DescribeCampaignBuild(const nlohmann::json& build);  // "ftalloc 0.1.0, commit 4f92d71…"

// Two records of one (case, allocator) agree: equal but for the measured latency_us.
bool SameCampaignRecord(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace ftalloc::reference

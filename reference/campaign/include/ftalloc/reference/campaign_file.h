// A campaign's JSON Lines files: one read back (an interrupted write tolerated), and the shard
// file a run appends to, case by case, resuming what an earlier run of the same campaign, shard
// and build wrote.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ftalloc/reference/campaign.h"

namespace ftalloc::reference {

// A campaign file read back: the header and the records, keyed by (case, allocator).
struct CampaignFile {
  nlohmann::json header;
  std::map<std::pair<std::int64_t, std::string>, nlohmann::json> records;
  std::int64_t duplicates = 0;  // records repeated identically (but for latency_us), dropped
  // Bytes of the file up to the end of its last complete line; a resumed run truncates the
  // file to this before appending. Less than the file's size when the last line is truncated.
  std::uint64_t complete_bytes = 0;
  bool truncated_last_line = false;
};

// Reads a JSON Lines campaign file. The first line must be a header; a last line without its
// newline, or that does not parse, is dropped (an interrupted write); any other bad line is an
// error naming the file and line, and so is a second, different record of one (case, allocator).
bool ReadCampaignFile(const std::string& path, CampaignFile* out, std::string* error);

// What a shard run finds at its output path, and whether it may append there.
struct CampaignResume {
  enum class Verdict {
    kNew,                   // no file, or an empty one: the run writes the header
    kResume,                // this campaign's, shard's and build's: its records are kept
    kIsDirectory,
    kUnreadable,            // not a campaign file (detail: the reader's error)
    kOtherCampaignOrShard,  // its header's campaign or shard differs
    kOtherBuild,            // written by another version or commit (detail: its build)
    kCannotCut,             // its truncated last line could not be cut off (detail: why)
  };
  Verdict verdict = Verdict::kNew;
  CampaignFile existing;   // kResume: what the file holds (a truncated last line already cut)
  std::string detail;      // see the verdicts
  std::string this_build;  // kOtherBuild: the running build, as DescribeCampaignBuild says it
  bool appendable() const { return verdict == Verdict::kNew || verdict == Verdict::kResume; }
};

// Checks `path` for the shard (shard_index of shard_count) of the campaign `identity`
// (CampaignIdentity) and, when resuming, cuts a truncated last line off the file.
CampaignResume ResumeCampaignFile(const std::string& path, const nlohmann::json& identity, int shard_index,
                                  int shard_count);

// Appends one shard's records to its file, flushed after each case: an interruption loses at
// most the case being written.
class CampaignShardWriter {
 public:
  // Opens `path` for appending after `resume` (appendable()); a new file gets the header
  // CampaignHeader(identity, shard). False with *error ("cannot write <path>").
  bool Open(const std::string& path, CampaignResume resume, const nlohmann::json& identity, int shard_index,
            int shard_count, std::string* error);
  // The shard's cases k (k mod count = index, k < cases) with some allocator's record missing.
  std::vector<std::int64_t> CasesToDo(const CampaignRunner& runner) const;
  // Runs case k for the allocators without a record and appends their records.
  bool RunCase(CampaignRunner& runner, std::int64_t k, std::string* error);
  std::int64_t written() const { return written_; }
  // Closes the file and reads it back: every record by (case, allocator), and their
  // bound_violations summed.
  bool Finish(std::vector<nlohmann::json>* records, int* bound_violations, std::string* error);

 private:
  std::string path_;
  CampaignFile existing_;
  int shard_index_ = 0, shard_count_ = 1;
  std::ofstream out_;
  std::vector<bool> skip_;
  std::int64_t written_ = 0;
};

}  // namespace ftalloc::reference

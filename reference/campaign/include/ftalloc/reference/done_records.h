// Which (case, allocator) records of one shard are already written, in memory that grows with
// the number of gaps, not of records: complete cases as intervals, and an allocator bit set for
// each case only partly written (at most one after an interruption). The resume index.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

namespace ftalloc::reference {

class DoneRecords {
 public:
  // The shard's cases are k = shard_index + i·shard_count < cases, i = 0, 1, …
  DoneRecords(std::int64_t cases = 0, int shard_index = 0, int shard_count = 1, int allocators = 0);

  // False when k is not one of the shard's cases or the allocator is out of range.
  bool Mark(std::int64_t k, int allocator);
  bool IsDone(std::int64_t k, int allocator) const;
  bool CaseDone(std::int64_t k) const;
  std::int64_t shard_cases() const { return shard_cases_; }
  std::int64_t CasesLeft() const;  // shard cases with some record missing
  std::int64_t records() const { return records_; }

 private:
  bool InShard(std::int64_t k) const;
  std::int64_t Local(std::int64_t k) const { return (k - shard_index_) / shard_count_; }
  void AddCompleteCase(std::int64_t i);
  std::int64_t shard_index_, shard_count_, shard_cases_;
  int allocators_;
  std::map<std::int64_t, std::int64_t> complete_;       // [first, end) of local indices
  std::map<std::int64_t, std::vector<bool>> partial_;  // local index → allocators written
  std::int64_t complete_cases_ = 0, records_ = 0;
};

}  // namespace ftalloc::reference

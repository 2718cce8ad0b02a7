#include "ftalloc/reference/done_records.h"

#include <iterator>

namespace ftalloc::reference {

DoneRecords::DoneRecords(std::int64_t cases, int shard_index, int shard_count, int allocators)
    : shard_index_(shard_index),
      shard_count_(shard_count),
      shard_cases_(cases > shard_index ? (cases - shard_index + shard_count - 1) / shard_count : 0),
      allocators_(allocators) {}

bool DoneRecords::InShard(std::int64_t k) const {
  return k >= shard_index_ && (k - shard_index_) % shard_count_ == 0 && Local(k) < shard_cases_;
}

bool DoneRecords::CaseDone(std::int64_t k) const {
  if (!InShard(k)) return false;
  const std::int64_t i = Local(k);
  auto it = complete_.upper_bound(i);  // the first interval starting after i
  return it != complete_.begin() && std::prev(it)->second > i;
}

bool DoneRecords::IsDone(std::int64_t k, int allocator) const {
  if (CaseDone(k)) return true;
  if (!InShard(k) || allocator < 0 || allocator >= allocators_) return false;
  const auto it = partial_.find(Local(k));
  return it != partial_.end() && it->second[static_cast<std::size_t>(allocator)];
}

bool DoneRecords::Mark(std::int64_t k, int allocator) {
  if (!InShard(k) || allocator < 0 || allocator >= allocators_) return false;
  if (IsDone(k, allocator)) return true;
  const std::int64_t i = Local(k);
  std::vector<bool>& written = partial_.try_emplace(i, static_cast<std::size_t>(allocators_), false).first->second;
  written[static_cast<std::size_t>(allocator)] = true;
  ++records_;
  for (const bool done : written) {
    if (!done) return true;
  }
  partial_.erase(i);
  AddCompleteCase(i);
  return true;
}

void DoneRecords::AddCompleteCase(std::int64_t i) {
  ++complete_cases_;
  auto next = complete_.lower_bound(i + 1);  // an interval starting right after i joins
  std::int64_t end = i + 1;
  if (next != complete_.end() && next->first == i + 1) {
    end = next->second;
    next = complete_.erase(next);
  }
  if (next != complete_.begin() && std::prev(next)->second == i) {
    std::prev(next)->second = end;
  } else {
    complete_.emplace(i, end);
  }
}

std::int64_t DoneRecords::CasesLeft() const { return shard_cases_ - complete_cases_; }

}  // namespace ftalloc::reference

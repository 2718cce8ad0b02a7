// `ftalloc campaign` at scale: peak memory does not grow with the number of cases (run and merge,
// plain and compressed), and a campaign of 10⁵ cases killed, resumed, sharded and merged equals
// the uninterrupted run record for record. Memory is a counter (ru_maxrss), not a timing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "cli_runner.h"
#include "ftalloc/reference/campaign_file.h"

namespace ftalloc::cli_test {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // ASan's quarantine and shadow memory swamp the peak
#else
constexpr bool kSanitized = false;
#endif

// The peak growth allowed from 10³ to 10⁴ cases: the old in-memory index took 4.4 KB a record,
// so the 27 000 more records of this campaign would add about 120 MB.
constexpr long kMarginKiB = 4 * 1024;

const std::string kAllocators = " --allocators active-set-sls,warm-active-set-wls,redistributed-pseudo-inverse";

struct Process {
  pid_t pid = -1;
};

// Starts `ftalloc <arguments>` (standard output and error to files) without waiting.
Process Start(const std::string& arguments) {
  Process process;
  const std::string command = "exec " + std::string(FTALLOC_BINARY) + " " + arguments + " >/dev/null 2>" + TempPath("err");
  process.pid = fork();
  if (process.pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return process;
}

// Waits for it: its exit code (−signal when killed) and its peak resident memory in KiB.
std::pair<int, long> Wait(const Process& process) {
  int status = 0;
  rusage usage{};
  wait4(process.pid, &status, 0, &usage);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  return {code, usage.ru_maxrss};
}

long PeakKiB(const std::string& arguments) {
  const auto [code, peak] = Wait(Start(arguments));
  EXPECT_EQ(code, 0) << arguments << ": " << ReadAll(TempPath("err"));
  return peak;
}

std::string Campaign(std::int64_t cases, const std::string& extra = "") {
  return "campaign --vehicle " + Vehicle("paper_auv") + " --vehicle " + Vehicle("bluerov2_heavy") + " --cases " +
         std::to_string(cases) + " --seed 3" + kAllocators + extra;
}

TEST(CliCampaignScale, PeakMemoryDoesNotGrowFromAThousandToTenThousandCases) {
  if (kSanitized) GTEST_SKIP() << "peak memory is not the program's under AddressSanitizer";
  for (const std::string compress : {"none", "zstd"}) {
    long peak[2], merge_peak[2];
    for (int i = 0; i < 2; ++i) {
      const std::int64_t cases = i == 0 ? 1000 : 10000;
      const std::string shard = TempPath("scale_" + compress + std::to_string(i) + ".jsonl");
      std::remove(shard.c_str());
      peak[i] = PeakKiB(Campaign(cases, " --jobs 2 --compress " + compress + " --output " + shard));
      merge_peak[i] = PeakKiB("campaign merge --compress " + compress + " " + TempPath("merged.jsonl") + " " + shard);
    }
    EXPECT_LE(peak[1] - peak[0], kMarginKiB) << compress << ": campaign " << peak[0] << " → " << peak[1] << " KiB";
    EXPECT_LE(merge_peak[1] - merge_peak[0], kMarginKiB)
        << compress << ": merge " << merge_peak[0] << " → " << merge_peak[1] << " KiB";
  }
}

// Reads two campaign files side by side: equal record for record but for latency_us.
void ExpectSameRecords(const std::string& a, const std::string& b, std::int64_t expected) {
  reference::CampaignFileReader x, y;
  std::string error;
  ASSERT_TRUE(x.Open(a, &error)) << error;
  ASSERT_TRUE(y.Open(b, &error)) << error;
  EXPECT_EQ(x.header()["campaign"], y.header()["campaign"]);
  reference::CampaignRecord r, s;
  std::int64_t count = 0;
  while (x.Next(&r, &error)) {
    ASSERT_TRUE(y.Next(&s, &error)) << b << " ends at record " << count << " " << error;
    ASSERT_TRUE(reference::SameCampaignRecord(r.value, s.value)) << "record " << count << ":\n" << r.line << "\n" << s.line;
    ++count;
  }
  EXPECT_EQ(error, "");
  EXPECT_FALSE(y.Next(&s, &error)) << b << " has more records than " << a;
  EXPECT_EQ(count, expected);
}

// Kills `ftalloc <arguments>` once `path` has grown past `bytes`.
void KillOnceWritten(const std::string& arguments, const std::string& path, off_t bytes) {
  const Process process = Start(arguments);
  struct stat info {};
  for (int wait = 0; wait < 6000; ++wait) {
    if (stat(path.c_str(), &info) == 0 && info.st_size > bytes) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(process.pid, SIGKILL);
  EXPECT_EQ(Wait(process).first, -SIGKILL) << "finished before it was killed: make the campaign longer";
}

TEST(CliCampaignScale, AHundredThousandCasesKilledResumedShardedAndMergedEqualOneRun) {
  const std::int64_t cases = kSanitized ? 10000 : 100000;  // the same steps, a tenth under ASan
  const std::string campaign = "campaign --vehicle " + Vehicle("paper_auv") + " --cases " + std::to_string(cases) +
                               " --seed 11 --allocators pseudo-inverse,redistributed-pseudo-inverse";
  const std::string whole = TempPath("whole.jsonl");
  std::remove(whole.c_str());
  ASSERT_EQ(Wait(Start(campaign + " --jobs 1 --output " + whole)).first, 0) << ReadAll(TempPath("err"));
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    const std::string compress = i == 1 ? "zstd" : "none";
    shards.push_back(TempPath("shard" + std::to_string(i) + ".jsonl"));
    std::remove(shards.back().c_str());
    const std::string arguments =
        campaign + " --shard " + std::to_string(i) + "/3 --compress " + compress + " --output " + shards.back();
    KillOnceWritten(arguments + " --jobs 2", shards.back(), i == 1 ? 200000 : 2000000);
    ASSERT_EQ(Wait(Start(arguments + " --jobs 1")).first, 0) << ReadAll(TempPath("err"));  // resumes
    EXPECT_NE(ReadAll(TempPath("err")).find("resuming"), std::string::npos);
  }
  const std::string merged = TempPath("merged.jsonl.zst");
  std::string arguments = "campaign merge --compress zstd " + merged;
  for (const std::string& shard : shards) arguments += " " + shard;
  ASSERT_EQ(Wait(Start(arguments)).first, 0) << ReadAll(TempPath("err"));
  ExpectSameRecords(whole, merged, 2 * cases);
}

}  // namespace
}  // namespace ftalloc::cli_test

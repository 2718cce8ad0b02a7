// Temporary files, a small campaign and its shard runs, for the campaign tests.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/campaign.h"
#include "ftalloc/reference/campaign_file.h"
#include "ftalloc/reference/campaign_shard_run.h"
#include "shipped_vehicles.h"

namespace ftalloc::reference {

inline std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/ftalloc_campaign_" + std::to_string(getpid()) + "_" + name;
}

inline std::string TempFile(const std::string& name, const std::string& content) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

// `cases` cases of two allocators on the shipped vehicles.
inline CampaignRunner SmallCampaign(std::int64_t cases) {
  CampaignOptions options;
  options.cases = cases;
  options.allocators = {"active-set-sls", "redistributed-pseudo-inverse"};
  CampaignRunner runner;
  std::string error;
  EXPECT_TRUE(runner.Init({LoadShippedVehicle("bluerov2_heavy"), LoadShippedVehicle("paper_auv")}, options,
                          AllAllocators(), &error))
      << error;
  return runner;
}

// Runs (or resumes) shard index/count of `runner` into `path`; the run's result.
inline ShardRunResult WriteShard(const CampaignRunner& runner, const std::string& path, int index, int count,
                                 int jobs, Compression compression) {
  const nlohmann::json identity = CampaignIdentity(runner.vehicles(), runner.options());
  CampaignResume resume = ResumeCampaignFile(path, identity, index, count, compression);
  EXPECT_TRUE(resume.appendable()) << resume.detail;
  ShardRunOptions options;
  options.shard_index = index;
  options.shard_count = count;
  options.jobs = jobs;
  options.compression = compression;
  ShardRunResult result;
  std::string error;
  EXPECT_TRUE(RunCampaignShard(runner, path, std::move(resume), identity, options, &result, &error)) << error;
  return result;
}

// Every record line of a campaign file, in file order, with its latency_us taken out.
inline std::vector<std::string> RecordLinesWithoutLatency(const std::string& path) {
  static const std::regex latency(R"("latency_us":[^,}]*,?)");
  CampaignFileReader reader;
  std::string error;
  EXPECT_TRUE(reader.Open(path, &error)) << error;
  std::vector<std::string> lines;
  CampaignRecord record;
  while (reader.Next(&record, &error)) lines.push_back(std::regex_replace(record.line, latency, ""));
  EXPECT_EQ(error, "");
  return lines;
}

}  // namespace ftalloc::reference

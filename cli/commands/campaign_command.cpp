// ftalloc campaign [merge]: parses the options and runs a shard (reference/campaign_file.h) or
// merges shard files (campaign_merge.h); the summary on standard output.
#include <malloc.h>
#include <unistd.h>

#include <iostream>
#include <memory>
#include <regex>

#include "commands.h"
#include "ftalloc/reference/campaign.h"
#include "ftalloc/reference/campaign_file.h"
#include "ftalloc/reference/campaign_merge.h"
#include "ftalloc/reference/campaign_shard_run.h"
#include "ftalloc/reference/pinned_latency.h"
#include "option_checks.h"
#include "progress_bar.h"
#include "fault_arguments.h"
#include "vehicle_arguments.h"

namespace ftalloc::cli {
namespace {

struct CampaignArguments {
  VehicleArguments vehicles;
  std::string output = "campaign.jsonl";
  std::string shard = "0/1";
  std::string fault_model = "effectiveness-aware";
  bool progress = false;
  std::string faults;  // "", all-single or all-pairs
  int max_fault_cases = kDefaultMaxFaultCases;
  int jobs = reference::AllowedCpuCount();
  std::string compress = "none";
  reference::CampaignOptions campaign;
  // merge
  std::string merge_output;
  std::vector<std::string> merge_inputs;
  bool allow_incomplete = false;
  reference::CampaignMergeOptions merge;
};

bool ParseShard(const std::string& text, int* index, int* count) {
  static const std::regex pattern(R"((\d{1,9})/(\d{1,9}))");
  std::smatch match;
  if (!std::regex_match(text, match, pattern)) return false;
  *index = std::stoi(match[1]);
  *count = std::stoi(match[2]);
  return *count >= 1 && *index < *count;
}

// Why --output cannot be appended to, in the command's words; empty when it can.
std::string ResumeRefusal(const std::string& path, const reference::CampaignResume& resume) {
  using Verdict = reference::CampaignResume::Verdict;
  switch (resume.verdict) {
    case Verdict::kNew:
    case Verdict::kResume:
      return {};
    case Verdict::kIsDirectory:
      return path + " is a directory";
    case Verdict::kUnreadable:
      return resume.detail + " (delete it or choose another --output)";
    case Verdict::kOtherCampaignOrShard:
      return path +
             " holds a different campaign or shard (seed, cases, allocators, fault model, vehicles or\n"
             "--shard differ from its header); delete it or choose another --output";
    case Verdict::kOtherBuild:
      return path + " was written by " + resume.detail + ", this is " + resume.this_build +
             ": resuming would mix two builds' records; delete it or choose another --output";
    case Verdict::kOtherCompression:
      return path + " is " + (resume.detail == "none" ? std::string("not compressed") : "compressed with " + resume.detail) +
             ": resume it with --compress " + resume.detail;
    case Verdict::kCannotCut:
      return "cannot cut the truncated last line of " + path + ": " + resume.detail;
  }
  return {};
}

// --compress: none or zstd (when this build has libzstd).
int ParseCompressOption(const char* command, const std::string& text, reference::Compression* compression) {
  const auto parsed = reference::ParseCompression(text);
  if (!parsed) {
    std::cerr << "ftalloc " << command << ": --compress: '" << text << "' is not none or zstd\n";
    return kExitInvalidInput;
  }
  if (*parsed == reference::Compression::kZstd && !reference::ZstdAvailable()) {
    std::cerr << "ftalloc " << command << ": --compress zstd: this ftalloc was built without libzstd (libzstd-dev)\n";
    return kExitInvalidInput;
  }
  *compression = *parsed;
  return kExitOk;
}

// Every record creates its allocator afresh, and glibc would hand each freed workspace back to
// the system and fault it in again for the next: 110 page faults a record, half the run time.
// Keeping freed memory (it is reused at once) leaves the peak unchanged.
void KeepFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
}

int RunCampaign(CampaignArguments& arguments) {
  KeepFreedMemory();
  int shard_index = 0, shard_count = 1;
  if (!ParseShard(arguments.shard, &shard_index, &shard_count)) {
    std::cerr << "ftalloc campaign: --shard: '" << arguments.shard << "' is not i/N with 0 ≤ i < N\n";
    return kExitInvalidInput;
  }
  if (int code = ParseFaultModelOption("campaign", arguments.fault_model, &arguments.campaign.fault_model);
      code != kExitOk) {
    return code;
  }
  reference::Compression compression = reference::Compression::kNone;
  if (int code = ParseCompressOption("campaign", arguments.compress, &compression); code != kExitOk) return code;
  std::vector<reference::Vehicle> vehicles;
  if (int code = LoadVehicleArguments("campaign", arguments.vehicles, &vehicles); code != kExitOk) return code;
  if (!arguments.faults.empty()) {
    const int code = ApplyGeneratedFaults("campaign", arguments.faults, arguments.max_fault_cases, &vehicles);
    if (code != kExitOk) return code;
    arguments.campaign.draw_fault_cases = true;
  }
  reference::CampaignRunner runner;
  std::string error;
  if (!runner.Init(std::move(vehicles), arguments.campaign, Registry::Global(), &error)) {
    std::cerr << "ftalloc campaign: --allocators: " << error << '\n';
    return kExitInvalidInput;
  }
  const nlohmann::json identity = reference::CampaignIdentity(runner.vehicles(), runner.options());
  const std::string& path = arguments.output;
  reference::CampaignResume resume =
      reference::ResumeCampaignFile(path, identity, shard_index, shard_count, compression);
  if (!resume.appendable()) {
    std::cerr << "ftalloc campaign: --output: " << ResumeRefusal(path, resume) << '\n';
    return kExitInvalidInput;
  }
  if (resume.verdict == reference::CampaignResume::Verdict::kResume) {
    std::cerr << "ftalloc campaign: resuming " << path << ": " << resume.done.records() << " record(s) kept"
              << (resume.truncated_last_line ? ", a truncated last line dropped" : "") << '\n';
  }
  reference::ShardRunOptions run;
  run.shard_index = shard_index;
  run.shard_count = shard_count;
  run.jobs = arguments.jobs;
  run.compression = compression;
  ProgressBar progress(resume.done.CasesLeft(), arguments.progress || isatty(STDERR_FILENO));
  run.on_case = [&progress](std::int64_t done, std::int64_t) { progress.Update(done); };
  reference::ShardRunResult result;
  if (!reference::RunCampaignShard(runner, path, std::move(resume), identity, run, &result, &error)) {
    std::cerr << "ftalloc campaign: --output: " << error << '\n';
    return kExitInternalFailure;
  }
  if (!result.pinned) std::cerr << "ftalloc campaign: the worker threads could not be pinned: latency_us is unpinned\n";
  std::string names;
  for (const reference::Vehicle& v : runner.vehicles()) names += (names.empty() ? "" : ", ") + v.name;
  std::cout << "vehicle(s) " << names << "; shard " << shard_index << "/" << shard_count << ": " << result.written
            << " record(s) written, " << result.summary.records() << " in " << path << '\n'
            << result.summary.Table();
  if (result.summary.bound_violations() > 0) {
    std::cerr << "ftalloc campaign: " << result.summary.bound_violations() << " command(s) outside their bounds\n";
    return kExitInternalFailure;
  }
  return kExitOk;
}

int RunMerge(CampaignArguments& arguments) {
  if (int code = ParseCompressOption("campaign merge", arguments.compress, &arguments.merge.compression);
      code != kExitOk) {
    return code;
  }
  reference::MergedCampaign merged;
  std::string error;
  if (!reference::MergeCampaignFiles(arguments.merge_inputs, arguments.merge_output, arguments.merge, &merged,
                                     &error)) {
    std::cerr << "ftalloc campaign merge: " << error << '\n';
    return error.rfind("cannot write " + arguments.merge_output, 0) == 0 ||
                   error.rfind("writing ", 0) == 0
               ? kExitInternalFailure
               : kExitInvalidInput;
  }
  std::cout << "merged " << arguments.merge_inputs.size() << " file(s) into " << arguments.merge_output << ": "
            << merged.records << " of " << merged.expected_records << " record(s), " << merged.duplicates
            << " duplicate(s) dropped" << (merged.header["mixed_provenance"].get<bool>() ? ", mixed provenance" : "")
            << '\n'
            << merged.summary.Table();
  if (!merged.complete()) {
    std::cerr << "ftalloc campaign merge: incomplete: " << merged.header["missing_records"]
              << " record(s) missing, the first in case " << merged.header["first_missing_case"]
              << " (a shard not run or not finished); " << arguments.merge_output
              << "'s header says \"complete\": false\n";
    return arguments.allow_incomplete ? kExitOk : kExitInternalFailure;
  }
  return kExitOk;
}

void AddCompressOption(CLI::App* command, std::string* compress) {
  command->add_option("--compress", *compress,
                      "none or zstd: write zstd frames (read back by merge, zstd -d and pandas'\n"
                      "read_json(..., lines=True, compression=\"zstd\")); files are read either way")
      ->capture_default_str();
}

}  // namespace

void AddCampaignCommand(CLI::App& app, int* exit_code) {
  auto arguments = std::make_shared<CampaignArguments>();
  CLI::App* campaign = app.add_subcommand(
      "campaign",
      "Monte Carlo over faults and demands: case k (0 ≤ k < --cases) draws a vehicle, a fault per actuator\n"
      "(with --fault-probability: failed, partial effectiveness, reduced range or stuck) and a demand\n"
      "(attainable, boundary or unattainable) from (--seed, k) alone, and runs every allocator on it.\n"
      "Writes JSON Lines to --output: a header with the campaign's arguments, then one record per case and\n"
      "allocator (inputs, status, error ‖W_v(Bu−τ)‖, effort, bound violations, iterations, latency).\n"
      "--shard i/N runs the cases with k mod N = i. Re-running with the same arguments and --output resumes:\n"
      "cases already written are skipped (a half-written last line is dropped). Exit 0; 2 on bad arguments\n"
      "or an --output of another campaign; 1 if a command leaves its bounds.\n"
      "`ftalloc campaign merge OUT IN...` combines shard files.");
  AddVehicleOptions(campaign, &arguments->vehicles);
  AddPriorityOption(campaign, &arguments->vehicles.priorities);
  campaign->add_option("--allocators", arguments->campaign.allocators, "Allocators to run (default: all)")
      ->delimiter(',');
  campaign->add_option("--cases", arguments->campaign.cases, "Number of cases of the whole campaign")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  campaign->add_option("--seed", arguments->campaign.seed, "Seed of the campaign")->capture_default_str()
      ->check(kSeed);
  campaign->add_option("--fault-probability", arguments->campaign.fault_probability,
                       "Probability that an actuator is faulted in a case")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  campaign->add_option("--faults", arguments->faults,
                       "all-single or all-pairs: each case draws one generated failure of its vehicle (every\n"
                       "single, or every single and double, actuator failure; uniform) instead of a fault per\n"
                       "actuator; --fault-probability is then unused");
  AddMaxFaultCasesOption(campaign, &arguments->max_fault_cases);
  AddFaultModelOption(campaign, &arguments->fault_model);
  campaign->add_option("--output,-o", arguments->output, "JSON Lines file to write or resume")->capture_default_str();
  campaign->add_option("--shard", arguments->shard,
                       "i/N: run the cases k with k mod N = i (e.g. $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)")
      ->capture_default_str();
  campaign->add_option("--jobs,-j", arguments->jobs,
                       "Worker threads, each pinned to its own CPU (default: the CPUs this process may use);\n"
                       "the records are the same, but for latency_us, whatever the number")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  AddCompressOption(campaign, &arguments->compress);
  campaign->add_flag("--progress", arguments->progress,
                     "Draw the progress bar on standard error even when it is not a terminal");

  CLI::App* merge = campaign->add_subcommand(
      "merge",
      "Combine shard files of one campaign into OUT: checks that their headers record the same campaign\n"
      "and the same ftalloc version and commit, drops identical duplicates, refuses two different records\n"
      "of one case and allocator, sorts by case and allocator, prints status counts and error percentiles\n"
      "per allocator. OUT's header records every shard's provenance and whether the merge is complete.\n"
      "Exit 2 on a bad or foreign file, mixed provenance or a conflict; 1 when records are missing (unless\n"
      "--allow-incomplete) or OUT cannot be written.");
  merge->add_option("OUT", arguments->merge_output, "Merged JSON Lines file")->required();
  merge->add_option("IN", arguments->merge_inputs, "Shard files")->required()->check(CLI::ExistingFile);
  merge->add_flag("--allow-incomplete", arguments->allow_incomplete,
                  "Exit 0 even when records are missing (OUT's header still says \"complete\": false)");
  merge->add_flag("--allow-mixed-provenance", arguments->merge.allow_mixed_provenance,
                  "Merge shards written by another ftalloc version or commit (each shard's provenance is kept\n"
                  "in OUT's header)");
  AddCompressOption(merge, &arguments->compress);
  merge->callback([arguments, exit_code] { *exit_code = RunMerge(*arguments); });
  campaign->callback([arguments, exit_code, merge] {
    if (merge->parsed()) return;
    *exit_code = RunCampaign(*arguments);
  });
}

}  // namespace ftalloc::cli

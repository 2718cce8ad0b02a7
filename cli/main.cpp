// ftalloc: fault-tolerant control allocation from the command line.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include "commands.h"
#include "ftalloc/eigen_abi.h"
#include "plugin_option.h"

namespace {

// A closed descriptor 1 would be reused by the next file opened, which would then receive the
// standard output: refuse to start instead.
bool StandardOutputOpen() { return fcntl(STDOUT_FILENO, F_GETFD) != -1 || errno != EBADF; }

// Output lost to a full disk or a closed pipe shows only when the buffers are flushed.
bool StandardOutputWritten() {
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  return flushed && std::cout.good() && std::ferror(stdout) == 0;
}

int Run(int argc, char** argv) {
  ftalloc::cli::RegisterAllAllocators();
  std::string plugin_error;
  if (!ftalloc::cli::LoadPlugins(argc, argv, &plugin_error)) {
    std::fprintf(stderr, "ftalloc: %s\n", plugin_error.c_str());
    return ftalloc::cli::kExitInvalidInput;
  }
  CLI::App app{
      "ftalloc — fault-tolerant control allocation: turns a demanded force/moment τ into actuator\n"
      "commands u under bounds and actuator faults, with several allocators behind one interface."};
  app.require_subcommand(1);
  app.fallthrough();  // --plugin after the subcommand too
  std::vector<std::string> plugin_paths;
  ftalloc::cli::AddPluginOption(app, &plugin_paths);
  int exit_code = ftalloc::cli::kExitOk;
  ftalloc::cli::AddListCommand(app, &exit_code);
  ftalloc::cli::AddSolveCommand(app, &exit_code);
  ftalloc::cli::AddCompareCommand(app, &exit_code);
  ftalloc::cli::AddSimulateCommand(app, &exit_code);
  ftalloc::cli::AddMarginsCommand(app, &exit_code);
  ftalloc::cli::AddCampaignCommand(app, &exit_code);
  ftalloc::cli::AddRecommendCommand(app, &exit_code);
  ftalloc::cli::AddAccuracyCommand(app, &exit_code);
  ftalloc::cli::AddVehicleCommand(app, &exit_code);
  ftalloc::cli::AddReportCommand(app, &exit_code, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the parse error
    return code == 0 ? 0 : ftalloc::cli::kExitInvalidInput;
  }
  return ftalloc::cli::ReportPluginDefects(exit_code);
}

}  // namespace

int main(int argc, char** argv) {
  if (!StandardOutputOpen()) {
    std::fprintf(stderr, "ftalloc: cannot write standard output: it is closed\n");
    return ftalloc::cli::kExitInternalFailure;
  }
  if (!ftalloc::LinkedEigenAllocatorIsLibrarys()) {  // a build defect: memory would be freed wrongly
    std::fprintf(stderr, "ftalloc: internal error: the Eigen allocator linked is not ftalloc's (docs/library.md)\n");
    return ftalloc::cli::kExitInternalFailure;
  }
  int exit_code = ftalloc::cli::kExitOk;
  try {
    exit_code = Run(argc, argv);
  } catch (const std::exception& e) {  // the last line of defence: a bug, but never an abort
    std::fprintf(stderr, "ftalloc: internal error: %s\n", e.what());
    exit_code = ftalloc::cli::kExitInternalFailure;
  }
  if (!StandardOutputWritten()) {
    std::fprintf(stderr, "ftalloc: cannot write standard output: %s\n",
                 errno != 0 ? std::strerror(errno) : "write failed");
    if (exit_code == ftalloc::cli::kExitOk) exit_code = ftalloc::cli::kExitInternalFailure;
  }
  return exit_code;
}

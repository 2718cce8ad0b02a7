// The subcommands of `ftalloc`. Each adds itself to the app and runs through a callback that
// stores its exit code; the logic lives in the libraries below the CLI.
#pragma once

#include <CLI/CLI.hpp>

namespace ftalloc::cli {

// Exit codes of every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitInternalFailure = 1;
constexpr int kExitInvalidInput = 2;
constexpr int kExitPluginDefect = 3;  // the command ran, but a plugin allocator answered out of contract

void AddListCommand(CLI::App& app, int* exit_code);
void AddSolveCommand(CLI::App& app, int* exit_code);
void AddCompareCommand(CLI::App& app, int* exit_code);
void AddSimulateCommand(CLI::App& app, int* exit_code);
void AddMarginsCommand(CLI::App& app, int* exit_code);
void AddCampaignCommand(CLI::App& app, int* exit_code);
void AddRecommendCommand(CLI::App& app, int* exit_code);
void AddAccuracyCommand(CLI::App& app, int* exit_code);
void AddVehicleCommand(CLI::App& app, int* exit_code);  // vehicle check, vehicle from-csv
// argc/argv: recorded in the report's inputs (report_inputs.json).
void AddReportCommand(CLI::App& app, int* exit_code, int argc, char** argv);

// Registers every allocator this binary links (ftalloc::algorithms' and the optional targets').
void RegisterAllAllocators();

}  // namespace ftalloc::cli

// The subcommands: each registers its options on the CLI and runs with them.
#pragma once

#include <CLI/CLI.hpp>

namespace app {

// Exit codes shared by the subcommands.
inline constexpr int kExitOk = 0;
// Unreadable or malformed input, a segment map that fits too few markers, unwritable output.
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;       // an unknown option, a missing or out-of-range value
inline constexpr int kExitTooLittle = 3;   // too little data to tell a topology
inline constexpr int kExitSomeFailed = 4;  // batch: some trials or sessions failed, the rest are done

// Each Add*Command registers a subcommand whose callback stores its exit code in *exit_code.
void AddSynthCommand(CLI::App& cli, int* exit_code);
void AddTopologyCommand(CLI::App& cli, int* exit_code);
void AddEvalCommand(CLI::App& cli, int* exit_code);
void AddInfoCommand(CLI::App& cli, int* exit_code);
void AddSkeletonCommand(CLI::App& cli, int* exit_code);
void AddVirtualMarkersCommand(CLI::App& cli, int* exit_code);
void AddBatchCommand(CLI::App& cli, int* exit_code);
void AddConvertCommand(CLI::App& cli, int* exit_code);
void AddSegmentsCommand(CLI::App& cli, int* exit_code);

}  // namespace app

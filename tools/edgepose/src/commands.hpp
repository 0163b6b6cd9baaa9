// SPDX-License-Identifier: Apache-2.0
/// The CLI's subcommands; each parses its own options and prints its own --help.
#pragma once

#include <span>

namespace edgepose::tools {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);  ///< argv[1] is the command name
};

std::span<const Command> commands();

/// Exit codes shared by all subcommands.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  ///< the work failed (a component faulted)
constexpr int kExitUsage = 2;    ///< the user's input was wrong (arguments, board, files)

}  // namespace edgepose::tools

// SPDX-License-Identifier: Apache-2.0
// Runs the edgepose CLI as a child process (through the cross emulator when there is one) and
// collects its exit code, stdout and stderr, with a deadline so a hang fails instead of blocking.
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace edgepose::test {

struct CliResult {
  int exit_code = -1;  ///< -1: killed at the deadline
  int signal = 0;      ///< the signal that ended it, if any
  std::string out;
  std::string err;
};

/// Starts the CLI with `args`; after `signal_after_ms` (if >= 0) sends SIGTERM; kills it at
/// `deadline_ms`. `cwd` empty: the test's working directory.
CliResult run_cli(const std::vector<std::string>& args, int deadline_ms = 30000, int signal_after_ms = -1,
                  const std::string& cwd = "");

/// Same, sending SIGTERM once `terminate` becomes true (run it on a thread beside a peer).
CliResult run_cli_until(const std::vector<std::string>& args, const std::atomic<bool>& terminate, int deadline_ms = 60000,
                        const std::string& cwd = "");

/// Number of lines in s (a final line without '\n' counts).
int line_count(const std::string& s);

}  // namespace edgepose::test

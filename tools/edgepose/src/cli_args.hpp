// SPDX-License-Identifier: Apache-2.0
/// CliArgs: the small argument reader every subcommand uses (--flag, --key value, positionals).
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace edgepose::tools {

class CliArgs {
 public:
  /// `flags` take no value (--json, --help); `options` take one (--board FILE).
  CliArgs(int argc, char** argv, int first, std::set<std::string> flags, std::set<std::string> options);

  /// Empty when the command line was well formed, else a one-line message.
  const std::string& error() const { return error_; }
  bool flag(const std::string& name) const { return flags_set_.contains(name); }
  std::optional<std::string> option(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::set<std::string> flags_set_;
  std::vector<std::pair<std::string, std::string>> options_set_;
  std::vector<std::string> positionals_;
  std::string error_;
};

}  // namespace edgepose::tools

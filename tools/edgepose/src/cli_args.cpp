// SPDX-License-Identifier: Apache-2.0
#include "cli_args.hpp"

namespace edgepose::tools {

CliArgs::CliArgs(int argc, char** argv, int first, std::set<std::string> flags, std::set<std::string> options) {
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h") {
      flags_set_.insert("--help");
    } else if (flags.contains(arg)) {
      flags_set_.insert(arg);
    } else if (options.contains(arg)) {
      if (i + 1 >= argc) {
        error_ = arg + " needs a value";
        return;
      }
      options_set_.emplace_back(arg, argv[++i]);
    } else if (arg.rfind("--", 0) == 0) {
      error_ = "unknown option " + arg;
      return;
    } else {
      positionals_.push_back(arg);
    }
  }
}

std::optional<std::string> CliArgs::option(const std::string& name) const {
  for (const auto& [k, v] : options_set_) {
    if (k == name) return v;
  }
  return std::nullopt;
}

}  // namespace edgepose::tools

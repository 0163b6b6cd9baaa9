// SPDX-License-Identifier: Apache-2.0
// edgepose: one CLI for the runner and the tools. User errors print one line and exit 2;
// runtime failures exit 1.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "board_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"

namespace {

using edgepose::tools::Command;

void print_usage(std::FILE* out) {
  std::fputs("usage: edgepose <command> [options]   (edgepose <command> --help for each)\n\ncommands:\n", out);
  for (const Command& c : edgepose::tools::commands()) std::fprintf(out, "  %-12s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    print_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  for (const Command& c : edgepose::tools::commands()) {
    if (std::strcmp(argv[1], c.name) == 0) return c.run(argc, argv);
  }
  std::fprintf(stderr, "edgepose: unknown command '%s' (edgepose --help lists them)\n", argv[1]);
  return 2;
}

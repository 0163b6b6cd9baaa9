// SPDX-License-Identifier: Apache-2.0
// edgepose board: validates a board file and prints what it declares.
#include <cstdio>

#include "backend_registry.hpp"
#include "board_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "json_line.hpp"

namespace edgepose::tools {

int cmd_board(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--json", "--help"}, {});
  if (args.flag("--help")) {
    std::puts("usage: edgepose board BOARD.yaml [--json]\n\n"
              "Validates a board file (schema, value ranges, backend names) and lists its sources and\n"
              "outputs, marking backends this binary does not have. Exit 2 with one line if invalid.");
    return kExitOk;
  }
  if (!args.error().empty() || args.positionals().size() != 1) {
    std::fprintf(stderr, "edgepose board: %s\n", args.error().empty() ? "expected one board file" : args.error().c_str());
    return kExitUsage;
  }
  auto board = load_board(args.positionals()[0]);
  if (!board) {
    std::fprintf(stderr, "edgepose board: %s\n", board.error().message().data());
    return kExitUsage;
  }
  std::string missing;
  for (const SourceSpec& s : board->sources) {
    if (!find_backend(s.backend)->built) missing += (missing.empty() ? "" : " ") + s.backend;
  }
  for (const OutputSpec& o : board->outputs) {
    if (!find_backend(o.kind)->built) missing += (missing.empty() ? "" : " ") + o.kind;
  }
  if (args.flag("--json")) {
    JsonLine j;
    j.add("board", board->name).add("valid", true).add("arch", board->arch).add("toolchain", board->toolchain)
        .add("sources", static_cast<std::uint64_t>(board->sources.size()))
        .add("outputs", static_cast<std::uint64_t>(board->outputs.size()))
        .add("not_built", missing).add("runnable_here", missing.empty());
    std::puts(j.str().c_str());
  } else {
    std::printf("%s: valid board '%s' (%s%s%s)\n", board->file.c_str(), board->name.c_str(), board->arch.c_str(),
                board->toolchain.empty() ? "" : ", toolchain ", board->toolchain.c_str());
    for (const SourceSpec& s : board->sources) {
      std::printf("  source %-10s %-14s %s%s\n", s.name.c_str(), s.backend.c_str(), s.path.empty() ? s.address.c_str() : s.path.c_str(),
                  find_backend(s.backend)->built ? "" : "   [not built in this binary]");
    }
    for (const OutputSpec& o : board->outputs) {
      std::printf("  output %-14s %s%s\n", o.kind.c_str(), o.path.empty() ? o.address.c_str() : o.path.c_str(),
                  find_backend(o.kind)->built ? "" : "   [not built in this binary]");
    }
  }
  return kExitOk;
}

}  // namespace edgepose::tools

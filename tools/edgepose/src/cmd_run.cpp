// SPDX-License-Identifier: Apache-2.0
// edgepose run: loads a board and runs its pipeline until the data ends or SIGINT/SIGTERM.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "board_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "json_line.hpp"
#include "runner.hpp"

namespace edgepose::tools {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
}  // namespace

int cmd_run(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--json", "--help", "--quiet"}, {"--board", "--max-frames"});
  if (args.flag("--help")) {
    std::puts("usage: edgepose run --board BOARD.yaml [--max-frames N] [--quiet] [--json]\n\n"
              "Builds the board's pipeline (a scan source -> a scan estimator, or a camera / image folder ->\n"
              "an image estimator; then the outputs), prints a status line every runner.status_period_ms on\n"
              "stderr, and stops cleanly at the end of the data, after N frames, or on SIGINT/SIGTERM,\n"
              "publishing a final 'lost' status. A silent or vanished source publishes 'lost' (cameras\n"
              "reconnect by themselves). --json prints a summary object on stdout's last line.\n"
              "Exit 0 on a clean stop, 1 if a component faulted, 2 on a bad board.");
    return kExitOk;
  }
  if (!args.error().empty() || !args.option("--board") || !args.positionals().empty()) {
    std::fprintf(stderr, "edgepose run: %s\n", !args.error().empty() ? args.error().c_str() : "--board BOARD.yaml is required");
    return kExitUsage;
  }
  std::size_t max_frames = 0;
  if (auto v = args.option("--max-frames")) {
    char* end = nullptr;
    max_frames = std::strtoull(v->c_str(), &end, 10);
    if (end == v->c_str() || *end != '\0') {
      std::fprintf(stderr, "edgepose run: --max-frames: expected a whole number, got '%s'\n", v->c_str());
      return kExitUsage;
    }
  }
  install_signal_handlers();  // before the pipeline is built: a stop request during setup is honoured too
  auto board = load_board(*args.option("--board"));
  if (!board) {
    std::fprintf(stderr, "edgepose run: %s\n", board.error().message().data());
    return kExitUsage;
  }
  auto runner = Runner::build(*board);
  if (!runner) {
    std::fprintf(stderr, "edgepose run: %s: %s\n", board->file.c_str(), runner.error().message().data());
    return kExitUsage;
  }
  auto summary = (*runner)->run(g_stop, max_frames, args.flag("--quiet") ? nullptr : stderr);
  if (!summary) {
    std::fprintf(stderr, "edgepose run: stopped on a fault: %s\n", summary.error().message().data());
    return kExitFailure;
  }
  if (args.flag("--json")) {
    JsonLine j;
    j.add("board", board->name).add("frames", summary->frames).add("published", summary->published)
        .add("usable", summary->usable).add("sink_failures", summary->sink_failures).add("timeouts", summary->timeouts)
        .add("corrupt", summary->corrupt).add("watchdog_trips", summary->watchdog_trips)
        .add("estimator_errors", summary->estimator_errors).add("elapsed_s", summary->elapsed_s).add("end", summary->end_reason);
    std::puts(j.str().c_str());
  } else if (!args.flag("--quiet")) {
    std::fprintf(stderr, "edgepose run: stopped (%s) after %llu frames\n", summary->end_reason,
                 static_cast<unsigned long long>(summary->frames));
  }
  return kExitOk;
}

}  // namespace edgepose::tools

// SPDX-License-Identifier: Apache-2.0
#include "runner.hpp"

#include <unistd.h>

#include <thread>

#include "backend_registry.hpp"
#include "edgepose/core/time.hpp"

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
core::Error named(const char* what, const std::string& name, const core::Error& e) {
  return make_error(e.code, "runner", "%s '%s': %s", what, name.c_str(), e.message().data());
}
}  // namespace

Runner::Runner(const Board& board)
    : board_(board), watchdog_(std::int64_t{board.runner.watchdog_ms} * core::kNsPerMs) {}

core::Result<std::unique_ptr<Runner>> Runner::build(const Board& board) {
  auto input = make_pipeline_input(board);
  if (!input) return fail(input.error());
  return build(board, std::move(*input));
}

core::Result<std::unique_ptr<Runner>> Runner::build(const Board& board, std::unique_ptr<PipelineInput> input) {
  std::unique_ptr<Runner> runner(new Runner(board));
  runner->input_ = std::move(input);
  if (auto ok = runner->input_->configure(); !ok) return fail(named("source", board.estimator.input, ok.error()));
  for (const OutputSpec& out : board.outputs) {
    auto sink = make_pose_sink(out, runner->clock_);
    if (!sink) return fail(named("output", out.kind, sink.error()));
    if (auto ok = (*sink)->configure(); !ok) return fail(named("output", out.kind, ok.error()));
    if (auto* serviced = dynamic_cast<ServicedOutput*>(sink->get())) runner->serviced_.push_back(serviced);
    runner->sinks_.push_back(std::move(*sink));
  }
  return runner;
}

std::uint64_t Runner::publish(const core::PoseMsg& pose) noexcept {
  std::lock_guard lock(sinks_mutex_);
  std::uint64_t failures = 0;
  for (auto& sink : sinks_) {
    if (!sink->publish(pose)) ++failures;
  }
  if (pose.usable()) last_frames_ = pose;
  return failures;
}

std::uint64_t Runner::publish_status(core::PoseStatus status) noexcept {
  core::PoseMsg pose;
  {
    std::lock_guard lock(sinks_mutex_);
    pose.parent = last_frames_.parent;  // same frames as the poses it stands in for
    pose.child = last_frames_.child;
    pose.sequence = sequence_++;
  }
  pose.status = status;
  pose.t_capture_ns = clock_.now_ns();
  return publish(pose);
}

void Runner::serve(const std::atomic<bool>& done) noexcept {
  constexpr std::int64_t kPollNs = 2 * core::kNsPerMs;
  while (!done.load()) {
    const std::int64_t round_end = clock_.now_ns() + kPollNs;
    bool waited = false;
    for (ServicedOutput* out : serviced_) {
      (void)out->service(kPollNs);  // failures are the outputs' own counters
      waited = waited || out->waits_in_service();
    }
    if (!waited) clock_.sleep_until_ns(round_end);
    if (const auto stalled = watchdog_.check(clock_.now_ns())) (void)publish_status(*stalled);
  }
}

core::Result<RunSummary> Runner::run(const std::atomic<bool>& stop, std::size_t max_frames, std::FILE* status) {
  if (max_frames == 0) max_frames = board_.runner.max_frames;
  EDGEPOSE_TRY(input_->source().start());
  for (auto& sink : sinks_) EDGEPOSE_TRY(sink->start());

  RunSummary summary;
  const bool tty = status != nullptr && isatty(fileno(status));
  const std::int64_t t0 = clock_.now_ns();
  const std::int64_t timeout_ns = std::int64_t{board_.runner.acquire_timeout_ms} * core::kNsPerMs;
  const std::int64_t period_ns = std::int64_t{board_.runner.status_period_ms} * core::kNsPerMs;
  std::int64_t next_status = t0 + period_ns;
  core::PoseStatus last_status = core::PoseStatus::lost;
  std::uint64_t last_sequence = 0;
  std::int64_t last_latency_ns = 0;

  auto print_status = [&](std::int64_t now) {
    if (status == nullptr) return;
    const double s = static_cast<double>(now - t0) / 1e9;
    std::fprintf(status, "%s%s: %llu frames, %.1f Hz, last %s seq %llu, latency %.2f ms, corrupt %llu, timeouts %llu, "
                         "sink errors %llu, watchdog %llu%s",
                 tty ? "\r" : "", board_.name.c_str(), static_cast<unsigned long long>(summary.frames),
                 s > 0 ? static_cast<double>(summary.frames) / s : 0.0, core::to_string(last_status).data(),
                 static_cast<unsigned long long>(last_sequence), static_cast<double>(last_latency_ns) / 1e6,
                 static_cast<unsigned long long>(input_->stats().corrupt),
                 static_cast<unsigned long long>(input_->stats().timeouts),
                 static_cast<unsigned long long>(summary.sink_failures),
                 static_cast<unsigned long long>(watchdog_.trips()), tty ? "   " : "");
    // Images the estimator refused: shown only when there are any (scan boards never have them).
    if (input_->estimator_errors() != 0) {
      std::fprintf(status, ", estimator errors %llu", static_cast<unsigned long long>(input_->estimator_errors()));
    }
    std::fputs(tty ? "" : "\n", status);
    std::fflush(status);
  };
  auto publish_counted = [&](const core::PoseMsg& pose) {
    summary.sink_failures += publish(pose);
    ++summary.published;
    if (pose.usable()) ++summary.usable;
  };
  auto status_counted = [&](core::PoseStatus s) {
    summary.sink_failures += publish_status(s);
    ++summary.published;
    last_status = s;
  };
  auto update_health = [&] {
    const hal::SourceStats stats = input_->stats();
    const codec::CellHealth health{static_cast<std::uint32_t>(summary.frames), static_cast<std::uint32_t>(stats.timeouts),
                                   static_cast<std::uint32_t>(stats.corrupt),
                                   static_cast<std::uint32_t>(watchdog_.trips())};
    for (ServicedOutput* out : serviced_) out->set_health(health);
  };

  watchdog_.progress(clock_.now_ns(), StallWatchdog::Phase::acquiring);
  std::atomic<bool> serving_done{false};
  std::thread service([this, &serving_done] { serve(serving_done); });
  auto finish = [&] {
    serving_done.store(true);
    service.join();
    (void)input_->source().stop();
    for (auto& sink : sinks_) (void)sink->stop();
  };

  summary.end_reason = "signal";
  while (!stop.load()) {
    if (max_frames != 0 && summary.frames >= max_frames) {
      summary.end_reason = "max_frames";
      break;
    }
    watchdog_.progress(clock_.now_ns(), StallWatchdog::Phase::acquiring);
    auto acquired = input_->acquire(timeout_ns);
    const std::int64_t now = clock_.now_ns();
    if (acquired) {
      watchdog_.progress(clock_.now_ns(), StallWatchdog::Phase::estimating);
      std::uint64_t sequence = 0;
      {
        std::lock_guard lock(sinks_mutex_);
        sequence = sequence_++;
      }
      const std::uint64_t refused = input_->estimator_errors();
      core::PoseMsg pose = input_->estimate(sequence);
      const std::int64_t t_host_ns = input_->held_host_ns();
      input_->release();  // before publishing: the camera may fill the buffer again meanwhile
      pose.latency_ns = clock_.now_ns() - t_host_ns;  // host clock: the sample time may be a sensor's
      if (refused == 0 && input_->estimator_errors() != 0 && status != nullptr) {
        // The first refused image says why on one line; later ones are counted in the status line.
        char line[256];
        std::fprintf(status, "%swarning: estimator refused an image (published fault): %s\n", tty ? "\n" : "",
                     core::format_error(*input_->last_estimator_error(), line, sizeof line).data());
      }
      ++summary.frames;
      update_health();
      publish_counted(pose);
      last_status = pose.status;
      last_sequence = pose.sequence;
      last_latency_ns = pose.latency_ns;
    } else {
      const core::Error& e = acquired.error();
      if (e.code == Errc::end_of_stream) {
        summary.end_reason = "end of data";
        break;
      }
      char line[256];
      switch (e.code) {
        case Errc::timeout:
        case Errc::disconnected:
          status_counted(core::PoseStatus::lost);  // no fresh data: say so, never repeat a pose
          break;
        case Errc::corrupt_data:
        case Errc::truncated:
        case Errc::not_found:
        case Errc::overflow:
        case Errc::unsupported:
        case Errc::io_error:
          // One bad sample (counted by the source): report it on one line and go on.
          if (status != nullptr) std::fprintf(status, "%swarning: skipped %s\n", tty ? "\n" : "", core::format_error(e, line, sizeof line).data());
          break;
        default:
          status_counted(core::PoseStatus::fault);
          summary.end_reason = "source fault";
          finish();
          return fail(e);
      }
      update_health();
    }
    if (now >= next_status) {
      print_status(now);
      next_status += period_ns;
    }
  }
  // Tell consumers the stream ended: a final status-only message, never a stale pose.
  status_counted(core::PoseStatus::lost);
  summary.elapsed_s = static_cast<double>(clock_.now_ns() - t0) / 1e9;
  summary.watchdog_trips = watchdog_.trips();
  print_status(clock_.now_ns());
  if (tty) std::fputc('\n', status);
  summary.timeouts = input_->stats().timeouts;
  summary.corrupt = input_->stats().corrupt;
  summary.estimator_errors = input_->estimator_errors();
  finish();
  return summary;
}

}  // namespace edgepose::tools

// SPDX-License-Identifier: Apache-2.0
#include "runner.hpp"

#include <unistd.h>

#include "backend_registry.hpp"
#include "edgepose/core/time.hpp"

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
const SourceSpec& input_of(const Board& board) {
  for (const SourceSpec& s : board.sources) {
    if (s.name == board.estimator.input) return s;
  }
  return board.sources.front();  // load_board guarantees the input exists
}

core::Error named(const char* what, const std::string& name, const core::Error& e) {
  return make_error(e.code, "runner", "%s '%s': %s", what, name.c_str(), e.message().data());
}
}  // namespace

Runner::Runner(const Board& board) : board_(board) {}

core::Result<std::unique_ptr<Runner>> Runner::build(const Board& board) {
  std::unique_ptr<Runner> runner(new Runner(board));
  const SourceSpec& input = input_of(board);
  auto source = make_scan_source(input, board.capacities);
  if (!source) return fail(named("source", input.name, source.error()));
  runner->source_ = std::move(*source);
  auto estimator = make_scan_estimator(board);
  if (!estimator) return fail(named("estimator", board.estimator.kind, estimator.error()));
  runner->estimator_ = std::move(*estimator);
  if (auto ok = runner->source_->configure(); !ok) return fail(named("source", input.name, ok.error()));
  for (const OutputSpec& out : board.outputs) {
    auto sink = make_pose_sink(out);
    if (!sink) return fail(named("output", out.kind, sink.error()));
    if (auto ok = (*sink)->configure(); !ok) return fail(named("output", out.kind, ok.error()));
    runner->sinks_.push_back(std::move(*sink));
  }
  return runner;
}

void Runner::publish(const core::PoseMsg& pose, RunSummary& summary) noexcept {
  for (auto& sink : sinks_) {
    if (!sink->publish(pose)) ++summary.sink_failures;
  }
  ++summary.published;
  if (pose.usable()) ++summary.usable;
}

core::PoseMsg Runner::status_only(core::PoseStatus status) noexcept {
  core::PoseMsg pose;
  pose.parent = last_frames_.parent;  // same frames as the poses it stands in for
  pose.child = last_frames_.child;
  pose.status = status;
  pose.sequence = sequence_++;
  pose.t_capture_ns = core::monotonic_now_ns();
  return pose;
}

core::Result<RunSummary> Runner::run(const std::atomic<bool>& stop, std::size_t max_frames, std::FILE* status) {
  if (max_frames == 0) max_frames = board_.runner.max_frames;
  EDGEPOSE_TRY(source_->start());
  for (auto& sink : sinks_) EDGEPOSE_TRY(sink->start());

  RunSummary summary;
  const bool tty = status != nullptr && isatty(fileno(status));
  const std::int64_t t0 = core::monotonic_now_ns();
  const std::int64_t timeout_ns = std::int64_t{board_.runner.acquire_timeout_ms} * core::kNsPerMs;
  const std::int64_t period_ns = std::int64_t{board_.runner.status_period_ms} * core::kNsPerMs;
  std::int64_t next_status = t0 + period_ns;
  core::PoseMsg last;

  auto print_status = [&](std::int64_t now) {
    if (status == nullptr) return;
    const double s = static_cast<double>(now - t0) / 1e9;
    std::fprintf(status, "%s%s: %llu frames, %.1f Hz, last %s seq %llu, latency %.2f ms, corrupt %llu, timeouts %llu, "
                         "sink errors %llu%s",
                 tty ? "\r" : "", board_.name.c_str(), static_cast<unsigned long long>(summary.frames),
                 s > 0 ? static_cast<double>(summary.frames) / s : 0.0, core::to_string(last.status).data(),
                 static_cast<unsigned long long>(last.sequence), static_cast<double>(last.latency_ns) / 1e6,
                 static_cast<unsigned long long>(source_->stats().corrupt),
                 static_cast<unsigned long long>(source_->stats().timeouts),
                 static_cast<unsigned long long>(summary.sink_failures), tty ? "   " : "\n");
    std::fflush(status);
  };

  summary.end_reason = "signal";
  while (!stop.load()) {
    if (max_frames != 0 && summary.frames >= max_frames) {
      summary.end_reason = "max_frames";
      break;
    }
    auto scan = source_->acquire(timeout_ns);
    const std::int64_t now = core::monotonic_now_ns();
    if (scan) {
      last = estimator_->update(scan->view, sequence_++);
      last_frames_ = last;
      const std::int64_t t_host_ns = scan->view.meta.stamp.t_host_ns;
      (void)source_->release(*scan);
      last.latency_ns = core::monotonic_now_ns() - t_host_ns;  // host clock: the sample time may be a sensor's
      publish(last, summary);
      ++summary.frames;
    } else {
      const core::Error& e = scan.error();
      if (e.code == Errc::end_of_stream) {
        summary.end_reason = "end of data";
        break;
      }
      char line[256];
      switch (e.code) {
        case Errc::timeout:
          last = status_only(core::PoseStatus::lost);  // no fresh data: say so, never repeat a pose
          publish(last, summary);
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
        case Errc::disconnected:
          last = status_only(core::PoseStatus::lost);
          publish(last, summary);
          break;
        default:
          last = status_only(core::PoseStatus::fault);
          publish(last, summary);
          summary.end_reason = "source fault";
          (void)source_->stop();
          for (auto& sink : sinks_) (void)sink->stop();
          return fail(e);
      }
    }
    if (now >= next_status) {
      print_status(now);
      next_status += period_ns;
    }
  }
  // Tell consumers the stream ended: a final status-only message, never a stale pose.
  last = status_only(core::PoseStatus::lost);
  publish(last, summary);
  summary.elapsed_s = static_cast<double>(core::monotonic_now_ns() - t0) / 1e9;
  print_status(core::monotonic_now_ns());
  if (tty) std::fputc('\n', status);
  summary.timeouts = source_->stats().timeouts;
  summary.corrupt = source_->stats().corrupt;
  (void)source_->stop();
  for (auto& sink : sinks_) (void)sink->stop();
  return summary;
}

}  // namespace edgepose::tools

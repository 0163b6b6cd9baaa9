// SPDX-License-Identifier: Apache-2.0
// The Aravis GigE Vision simulator for tests: a private network namespace for the whole test
// binary (discovery stays off the real network) and arv-fake-gv-camera-0.8 run by its PID.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>

#include "edgepose/hal/frame_source.hpp"

namespace edgepose::test::aravis {

/// Where the simulator listens inside the namespace.
inline constexpr const char* kCameraAddress = "127.0.0.1";

/// Moves this process into a new network namespace with only `lo`, up. Call first in main(),
/// before any thread exists. On failure (no CAP_SYS_ADMIN, no simulator installed) records
/// why; skip_reason() then says it and every test of the binary skips.
void enter_private_network() noexcept;

/// Empty when the simulator can run here; else why not.
const std::string& skip_reason() noexcept;

/// arv-fake-gv-camera-0.8 options.
struct FakeCameraOptions {
  std::string genicam;        ///< -g FILE: another GenICam description; empty: the built-in one
  int lost_per_mille = 0;     ///< -r N: stream packets dropped per thousand
  std::string serial;         ///< -s SERIAL; empty: GV01
};

/// One simulator process. start() waits until it answers GVCP; the destructor stops it.
class FakeCamera {
 public:
  explicit FakeCamera(FakeCameraOptions options = {}) : options_(std::move(options)) {}
  ~FakeCamera() { stop(); }
  FakeCamera(const FakeCamera&) = delete;
  FakeCamera& operator=(const FakeCamera&) = delete;

  /// Starts it and waits (<= 3 s) until its Version register reads. False if it did not come up.
  bool start();
  /// SIGTERM and wait.
  void stop() noexcept;
  /// SIGKILL and wait: the camera vanishes without a word, like a pulled cable.
  void kill_hard() noexcept;
  pid_t pid() const noexcept { return pid_; }

 private:
  FakeCameraOptions options_;
  pid_t pid_ = -1;
};

/// Reads a register of the camera at kCameraAddress over GVCP with a client independent of the
/// source under test's Aravis connection (reads need no control privilege). -1 on failure.
long long read_camera_register(std::uint32_t address);

/// The simulator never resends a lost packet (PLATFORM.md), so on a loaded machine a frame now
/// and then arrives incomplete. Tests that are not about loss take the next complete frame:
/// up to 10 corrupt_data answers are skipped and counted in *incomplete.
core::Result<hal::Frame> next_complete(hal::FrameSource& source, std::int64_t timeout_ns, int* incomplete = nullptr);

/// A file written under the test scratch folder; returns its path.
std::string write_scratch_file(const std::string& name, const std::string& text);

}  // namespace edgepose::test::aravis

// SPDX-License-Identifier: Apache-2.0
#include "aravis_sim.hpp"

#include <net/if.h>
#include <sched.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <thread>
#include <vector>

#include "edgepose/hal/aravis/gvcp_client.hpp"
#include "test_files.hpp"

namespace edgepose::test::aravis {

namespace {

constexpr const char* kSimulator = "arv-fake-gv-camera-0.8";

std::string& reason() {
  static std::string r = "enter_private_network() was not called";
  return r;
}

bool on_path(const char* program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

}  // namespace

void enter_private_network() noexcept {
  if (!on_path(kSimulator)) {
    reason() = std::string(kSimulator) + " not found: install aravis-tools (tools/setup/host_packages.txt)";
    return;
  }
  if (::unshare(CLONE_NEWNET) != 0) {
    reason() = std::string("unshare(CLONE_NEWNET) failed (") + std::strerror(errno) +
               "): a private network namespace needs CAP_SYS_ADMIN; the GigE Vision simulator's discovery "
               "must not reach the real network";
    return;
  }
  // The new namespace has `lo` down; bring it up (what `ip link set lo up` does).
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ifreq request{};
  std::strncpy(request.ifr_name, "lo", IFNAMSIZ - 1);
  if (fd < 0 || ::ioctl(fd, SIOCGIFFLAGS, &request) != 0) {
    reason() = std::string("SIOCGIFFLAGS lo: ") + std::strerror(errno);
  } else {
    request.ifr_flags = static_cast<short>(request.ifr_flags | IFF_UP | IFF_RUNNING);
    if (::ioctl(fd, SIOCSIFFLAGS, &request) != 0) {
      reason() = std::string("SIOCSIFFLAGS lo up: ") + std::strerror(errno);
    } else {
      reason().clear();
    }
  }
  if (fd >= 0) ::close(fd);
}

const std::string& skip_reason() noexcept { return reason(); }

long long read_camera_register(std::uint32_t address) {
  hal::aravis::GvcpClient client;
  if (!client.open(kCameraAddress)) return -1;
  auto value = client.read_register(address, 200);
  return value ? static_cast<long long>(*value) : -1;
}

bool FakeCamera::start() {
  stop();
  std::vector<std::string> args = {kSimulator, "-i", kCameraAddress};
  if (!options_.genicam.empty()) args.insert(args.end(), {"-g", options_.genicam});
  if (options_.lost_per_mille > 0) args.insert(args.end(), {"-r", std::to_string(options_.lost_per_mille)});
  if (!options_.serial.empty()) args.insert(args.end(), {"-s", options_.serial});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ == 0) {
    // Quiet child: its log goes nowhere; it dies with us if the test crashes or is killed.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    std::freopen("/dev/null", "w", stdout);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  if (pid_ < 0) return false;
  for (int i = 0; i < 60; ++i) {
    if (read_camera_register(hal::aravis::GvcpClient::kVersionRegister) >= 0) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  stop();
  return false;
}

void FakeCamera::stop() noexcept {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

void FakeCamera::kill_hard() noexcept {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

core::Result<hal::Frame> next_complete(hal::FrameSource& source, std::int64_t timeout_ns, int* incomplete) {
  for (int i = 0;; ++i) {
    auto f = source.acquire(timeout_ns);
    if (f || f.error().code != core::Errc::corrupt_data || i == 10) return f;
    if (incomplete != nullptr) ++*incomplete;
  }
}

std::string write_scratch_file(const std::string& name, const std::string& text) {
  const std::string path = scratch_dir("aravis-" + name) + "/" + name;
  write_bytes(path, text);
  return path;
}

}  // namespace edgepose::test::aravis

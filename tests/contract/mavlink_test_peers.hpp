// SPDX-License-Identifier: Apache-2.0
// Test peers for the MAVLink sinks: a plain UDP receiver on loopback and a socat pty pair,
// each handing back what arrived as parsed frames.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "edgepose/codec/mavlink_frame.hpp"
#include "edgepose/core/time.hpp"

namespace edgepose::test {

/// Collects frames from a byte source until `count` arrived or `timeout_ms` passed.
template <typename ReadSome>
std::vector<codec::mavlink::Frame> collect_frames(codec::mavlink::Parser& parser, std::size_t count, int timeout_ms, ReadSome&& read_some) {
  std::vector<codec::mavlink::Frame> frames;
  const std::int64_t deadline = core::monotonic_now_ns() + std::int64_t{timeout_ms} * core::kNsPerMs;
  std::vector<std::uint8_t> buffer(4096);
  while (frames.size() < count && core::monotonic_now_ns() < deadline) {
    const std::size_t n = read_some(buffer);
    parser.feed(std::span(buffer.data(), n), [&](const codec::mavlink::Frame& f) { frames.push_back(f); });
  }
  return frames;
}

/// A UDP socket bound to 127.0.0.1 on an ephemeral port: the ground station of the tests.
class UdpReceiver {
 public:
  UdpReceiver() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("udp receiver bind");
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~UdpReceiver() { ::close(fd_); }
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;
  std::uint16_t port() const { return port_; }

  std::vector<codec::mavlink::Frame> frames(std::size_t count, int timeout_ms = 2000) {
    datagrams_ = 0;
    return collect_frames(parser_, count, timeout_ms, [&](std::vector<std::uint8_t>& buf) -> std::size_t {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) return 0;
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
      if (n > 0) ++datagrams_;
      return n > 0 ? static_cast<std::size_t>(n) : 0;
    });
  }
  /// Datagrams seen by the last frames() call.
  std::size_t datagrams() const { return datagrams_; }
  const codec::mavlink::ParserStats& stats() const { return parser_.stats(); }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::size_t datagrams_ = 0;
  codec::mavlink::Parser parser_;
};

/// `socat pty,raw,echo=0,link=A pty,raw,echo=0,link=B` in `dir`: a serial line with two ends.
/// The process is ended (by its pid) when this goes away.
class SocatPtyPair {
 public:
  explicit SocatPtyPair(const std::string& dir) : a_(dir + "/ptyA"), b_(dir + "/ptyB") {
    ::unlink(a_.c_str());
    ::unlink(b_.c_str());
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string left = "pty,raw,echo=0,link=" + a_;
      const std::string right = "pty,raw,echo=0,link=" + b_;
      ::execlp("socat", "socat", left.c_str(), right.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    struct stat st{};
    for (int i = 0; i < 250; ++i) {  // up to 5 s for both links
      if (::stat(a_.c_str(), &st) == 0 && ::stat(b_.c_str(), &st) == 0) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error("socat did not create " + a_ + " and " + b_ + " in 5 s (is socat installed?)");
  }
  ~SocatPtyPair() {
    if (pid_ <= 0) return;
    // socat once sat on a caught SIGTERM for minutes (1 in about 30 runs of these tests, it had
    // data for a full pty): give it 1 s, then SIGKILL, so a test never hangs on exit.
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  SocatPtyPair(const SocatPtyPair&) = delete;
  SocatPtyPair& operator=(const SocatPtyPair&) = delete;
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }

 private:
  std::string a_, b_;
  pid_t pid_ = -1;
};

}  // namespace edgepose::test

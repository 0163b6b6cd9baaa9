// SPDX-License-Identifier: Apache-2.0
#include "modbus_test_peer.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>

extern char** environ;

namespace edgepose::test::modbus {

ServiceThread::ServiceThread(hal::ModbusLink& link)
    : thread_([this, &link] {
        while (!stop_) {
          if (!link.poll(5'000'000)) ++failed_;
        }
      }) {}

ServiceThread::~ServiceThread() {
  stop_ = true;
  thread_.join();
}

RawClient::RawClient(std::uint16_t port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

RawClient::~RawClient() {
  if (fd_ >= 0) ::close(fd_);
}

void RawClient::send(const Bytes& bytes) const { (void)::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL); }

std::optional<Bytes> RawClient::receive(std::size_t n, int timeout_ms) const {
  Bytes out(n);
  std::size_t got = 0;
  while (got < n) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
    const ssize_t r = ::recv(fd_, out.data() + got, n - got, 0);
    if (r <= 0) return std::nullopt;
    got += static_cast<std::size_t>(r);
  }
  return out;
}

bool RawClient::silent(int quiet_ms) const {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, quiet_ms) == 0;
}

bool RawClient::closed_by_server(int timeout_ms) const {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return false;
  std::array<std::uint8_t, 16> b{};
  return ::recv(fd_, b.data(), b.size(), MSG_DONTWAIT) <= 0;
}

Bytes tcp_adu(std::uint16_t tid, const Bytes& pdu, std::uint8_t unit) {
  const std::size_t length = pdu.size() + 1;
  Bytes b(7 + pdu.size());
  b[0] = static_cast<std::uint8_t>(tid >> 8);
  b[1] = static_cast<std::uint8_t>(tid & 0xFF);
  b[4] = static_cast<std::uint8_t>(length >> 8);
  b[5] = static_cast<std::uint8_t>(length & 0xFF);
  b[6] = unit;
  std::copy(pdu.begin(), pdu.end(), b.begin() + 7);
  return b;
}

CommandResult run_command(const std::string& command, int timeout_s) {
  CommandResult r;
  const std::string full = "timeout " + std::to_string(timeout_s) + " " + command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) r.output += buffer.data();
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Process::Process(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  if (::posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) == 0) pid_ = pid;
}

void Process::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
}

PtyPair::PtyPair()
    : dir_((std::filesystem::temp_directory_path() / ("edgepose_rtu_" + std::to_string(::getpid()))).string()) {
  std::filesystem::create_directories(dir_);
  socat_ = std::make_unique<Process>(
      std::vector<std::string>{"socat", "pty,raw,echo=0,link=" + server_end(), "pty,raw,echo=0,link=" + peer_end()});
  for (int i = 0; i < 200 && !(std::filesystem::exists(server_end()) && std::filesystem::exists(peer_end())); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

PtyPair::~PtyPair() {
  socat_.reset();
  std::filesystem::remove_all(dir_);
}

namespace {
std::uint16_t free_port(int type) {
  const int fd = ::socket(AF_INET, type | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof a;
  (void)::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  (void)::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length);
  ::close(fd);
  return ntohs(a.sin_port);
}
}  // namespace

std::uint16_t free_tcp_port() { return free_port(SOCK_STREAM); }
std::uint16_t free_udp_port() { return free_port(SOCK_DGRAM); }

bool wait_for_listener(std::uint16_t port, int timeout_ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < until) {
    if (RawClient(port).connected()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace edgepose::test::modbus

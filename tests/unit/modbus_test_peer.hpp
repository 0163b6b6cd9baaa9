// SPDX-License-Identifier: Apache-2.0
// Test helpers for the Modbus transports: a service thread that polls a link, a raw TCP
// client that sends arbitrary bytes, and hand-built MBAP frames.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "edgepose/hal/modbus_link.hpp"

namespace edgepose::test::modbus {

using Bytes = std::vector<std::uint8_t>;

/// Calls link.poll(5 ms) in a loop on its own thread until destroyed.
class ServiceThread {
 public:
  explicit ServiceThread(hal::ModbusLink& link);
  ~ServiceThread();
  ServiceThread(const ServiceThread&) = delete;
  ServiceThread& operator=(const ServiceThread&) = delete;
  std::uint64_t failed_polls() const { return failed_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> failed_{0};
  std::thread thread_;
};

/// A blocking TCP client on 127.0.0.1 for sending hand-made bytes.
class RawClient {
 public:
  explicit RawClient(std::uint16_t port);
  ~RawClient();
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;
  bool connected() const { return fd_ >= 0; }
  void send(const Bytes& bytes) const;
  /// Reads exactly n bytes within timeout_ms; nullopt on silence, short read or close.
  std::optional<Bytes> receive(std::size_t n, int timeout_ms = 1000) const;
  /// True when nothing arrives for quiet_ms and the connection is still open.
  bool silent(int quiet_ms = 150) const;
  /// True when the server closes the connection within timeout_ms.
  bool closed_by_server(int timeout_ms = 1000) const;

 private:
  int fd_ = -1;
};

/// MBAP + PDU with transaction id `tid` and unit `unit` (Modbus TCP 4.4.1).
Bytes tcp_adu(std::uint16_t tid, const Bytes& pdu, std::uint8_t unit = 1);

/// The response ADU a server must send: same tid and unit, this PDU.
inline Bytes tcp_reply(std::uint16_t tid, const Bytes& pdu, std::uint8_t unit = 1) { return tcp_adu(tid, pdu, unit); }

/// Runs a shell command under `timeout`, returns its exit status and stdout.
struct CommandResult {
  int status = -1;
  std::string output;
};
CommandResult run_command(const std::string& command, int timeout_s = 20);

/// A child process (socat, a python peer) stopped with SIGTERM when destroyed.
class Process {
 public:
  explicit Process(const std::vector<std::string>& argv);
  ~Process() { stop(); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  bool running() const { return pid_ > 0; }
  void stop();

 private:
  int pid_ = -1;
};

/// A socat pty pair (PLATFORM.md): the server opens server_end(), the peers peer_end().
class PtyPair {
 public:
  PtyPair();
  ~PtyPair();
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;
  std::string server_end() const { return dir_ + "/server"; }
  std::string peer_end() const { return dir_ + "/peer"; }

 private:
  std::string dir_;
  std::unique_ptr<Process> socat_;
};

/// A TCP port on 127.0.0.1 that was free a moment ago.
std::uint16_t free_tcp_port();
/// A UDP port on 127.0.0.1 that was free a moment ago.
std::uint16_t free_udp_port();
/// True once something accepts connections on 127.0.0.1:port (polls up to timeout_ms).
bool wait_for_listener(std::uint16_t port, int timeout_ms = 10000);

}  // namespace edgepose::test::modbus

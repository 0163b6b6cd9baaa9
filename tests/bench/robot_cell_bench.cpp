// SPDX-License-Identifier: Apache-2.0
// The Modbus cell as a PLC sees it, on loopback: a libmodbus client reads the whole register
// map (52 registers) as fast as it can while poses are published at 100 Hz through
// ModbusCellSink on ModbusTcpServer, served by a thread that loops as the runner's does.
// Prints sustained reads/s, and publish-to-visible latency (publish() call to the first read
// that shows the new sequence). The same client then reads a pymodbus server (the peer) for
// the same time, for a reads/s ratio in the same run. Fails under 2,000 reads/s.
// usage: bench_robot_cell [seconds]
#include <modbus/modbus.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "edgepose/core/time.hpp"
#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#include "modbus_cell_sink.hpp"
#include "modbus_test_peer.hpp"

namespace {

using edgepose::core::monotonic_now_ns;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

// Reads `count` registers in a loop for `seconds`; calls on_read(registers, t_ns) after each.
template <typename F>
long long read_loop(std::uint16_t port, int count, double seconds, F&& on_read) {
  modbus_t* client = modbus_new_tcp("127.0.0.1", port);
  if (client == nullptr || modbus_connect(client) != 0) {
    std::fprintf(stderr, "bench_robot_cell: cannot connect to port %u\n", port);
    std::exit(1);
  }
  modbus_set_slave(client, 1);
  std::array<std::uint16_t, 125> regs{};
  long long reads = 0;
  const std::int64_t end = monotonic_now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (monotonic_now_ns() < end) {
    if (modbus_read_registers(client, 0, count, regs.data()) == count) {
      ++reads;
      on_read(regs, monotonic_now_ns());
    }
  }
  modbus_close(client);
  modbus_free(client);
  return reads;
}

}  // namespace

int main(int argc, char** argv) {
  namespace reg = edgepose::codec::reg;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  edgepose::hal::SteadyClock clock;
  edgepose::hal::modbus::ModbusTcpServer::Config server;
  server.port = 0;
  server.register_count = 64;
  server.writable_count = reg::kCommandCount;
  auto link = std::make_unique<edgepose::hal::modbus::ModbusTcpServer>(server);
  auto* tcp = link.get();
  edgepose::tools::ModbusCellConfig config;
  config.max_pose_age_ms = 1000;
  edgepose::tools::ModbusCellSink cell(std::move(link), config, clock);
  if (!cell.configure() || !cell.start()) {
    std::fprintf(stderr, "bench_robot_cell: cannot start the cell\n");
    return 1;
  }
  std::atomic<bool> stop{false};
  std::thread service([&] {
    while (!stop) (void)cell.service(2'000'000);  // the runner's service loop
  });
  // sequence i (1-based, the cell's own result counter) was published at published_ns[i].
  std::vector<std::int64_t> published_ns(static_cast<std::size_t>(seconds * 100) + 200, 0);
  std::thread estimator([&] {
    edgepose::core::PoseMsg pose;
    pose.status = edgepose::core::PoseStatus::ok;
    for (std::size_t i = 1; !stop && i < published_ns.size(); ++i) {
      pose.T_parent_child.translation().x() = 0.001 * static_cast<double>(i);
      published_ns[i] = monotonic_now_ns();
      (void)cell.publish(pose);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });

  std::uint32_t last_seq = 0;
  std::vector<double> visible_us;
  const int count = edgepose::codec::register_count(config.map);
  const long long reads = read_loop(tcp->bound_port(), count, seconds, [&](const auto& regs, std::int64_t t) {
    const std::uint32_t seq = (std::uint32_t{regs[reg::kSequence]} << 16) | regs[reg::kSequence + 1];  // abcd
    if (seq != last_seq && seq < published_ns.size() && published_ns[seq] != 0) {
      visible_us.push_back(static_cast<double>(t - published_ns[seq]) / 1e3);
      last_seq = seq;
    }
  });
  stop = true;
  estimator.join();
  service.join();
  (void)cell.stop();

  // The peer: a pymodbus server (tests/integration/peers/modbus_plc_server.py), same client.
  const std::uint16_t peer_port = edgepose::test::modbus::free_tcp_port();
  const std::string script = std::string(EDGEPOSE_SOURCE_DIR) + "/tests/integration/peers/modbus_plc_server.py";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/usr/bin/python3", "python3", script.c_str(), std::to_string(peer_port).c_str(), "100", nullptr);
    _exit(127);
  }
  long long peer_reads = 0;
  if (edgepose::test::modbus::wait_for_listener(peer_port)) {
    peer_reads = read_loop(peer_port, count, seconds, [](const auto&, std::int64_t) {});
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);

  const double rate = static_cast<double>(reads) / seconds;
  const double peer_rate = static_cast<double>(peer_reads) / seconds;
  std::printf("edgepose cell (ModbusCellSink on ModbusTcpServer): %.0f reads/s of %d registers over %.1f s\n", rate,
              count, seconds);
  std::printf("publish-to-visible: %zu poses, median %.1f us, p99 %.1f us, max %.1f us\n", visible_us.size(),
              percentile(visible_us, 0.5), percentile(visible_us, 0.99), percentile(visible_us, 1.0));
  std::printf("peer (pymodbus 3.0 server, same client): %.0f reads/s; edgepose / peer = %.1fx\n", peer_rate,
              peer_rate > 0 ? rate / peer_rate : 0.0);
  return rate >= 2000 && !visible_us.empty() ? 0 : 1;
}

// SPDX-License-Identifier: Apache-2.0
// Throughput of ModbusTcpServer on loopback: a libmodbus client reads 40 holding registers in a
// loop for a few seconds while the estimator side writes a 40-register pose at 100 Hz. Prints
// reads/s and the request round trip (median, p99, max). Fails under 2,000 reads/s.
// usage: bench_modbus_server [seconds]
#include <modbus/modbus.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "edgepose/hal/modbus/modbus_tcp_server.hpp"

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  edgepose::hal::modbus::ModbusTcpServer::Config config;
  config.port = 0;
  config.register_count = 64;
  edgepose::hal::modbus::ModbusTcpServer server(config);
  if (!server.configure() || !server.start()) {
    std::fprintf(stderr, "bench_modbus_server: cannot start the server\n");
    return 1;
  }
  std::atomic<bool> stop{false};
  std::thread service([&] {
    while (!stop) (void)server.poll(5'000'000);
  });
  std::thread estimator([&] {
    std::array<std::uint16_t, 40> pose{};
    for (std::uint16_t i = 0; !stop; ++i) {
      pose.fill(i);
      (void)server.write_registers(0, pose);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });

  modbus_t* client = modbus_new_tcp("127.0.0.1", server.bound_port());
  if (client == nullptr || modbus_connect(client) != 0) {
    std::fprintf(stderr, "bench_modbus_server: client cannot connect: %s\n", modbus_strerror(errno));
    return 1;
  }
  std::vector<double> rtt_us;
  rtt_us.reserve(200'000);
  std::array<std::uint16_t, 40> regs{};
  std::uint64_t failures = 0, torn = 0;
  const auto t_end = Clock::now() + std::chrono::duration<double>(seconds);
  const auto t0 = Clock::now();
  while (Clock::now() < t_end) {
    const auto t = Clock::now();
    if (modbus_read_registers(client, 0, 40, regs.data()) != 40) {
      ++failures;
      continue;
    }
    rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t).count());
    if (std::any_of(regs.begin(), regs.end(), [&](std::uint16_t v) { return v != regs[0]; })) ++torn;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  modbus_close(client);
  modbus_free(client);
  stop = true;
  service.join();
  estimator.join();

  std::sort(rtt_us.begin(), rtt_us.end());
  const auto at = [&](double q) { return rtt_us.empty() ? 0.0 : rtt_us[static_cast<std::size_t>(q * static_cast<double>(rtt_us.size() - 1))]; };
  const double rate = static_cast<double>(rtt_us.size()) / elapsed;
  std::printf("modbus_tcp_server: %zu reads of 40 registers in %.2f s = %.0f reads/s; round trip median %.1f us, "
              "p99 %.1f us, max %.1f us; %llu failed, %llu torn\n",
              rtt_us.size(), elapsed, rate, at(0.5), at(0.99), rtt_us.empty() ? 0.0 : rtt_us.back(),
              static_cast<unsigned long long>(failures), static_cast<unsigned long long>(torn));
  return rate >= 2000.0 && failures == 0 && torn == 0 ? 0 : 1;
}

// SPDX-License-Identifier: Apache-2.0
// edgepose bus-monitor: decodes what a robot cell sees on its buses (Modbus register map, CAN
// pose frames, MAVLink), one line per item, for bring-up. docs/bus-monitor.md.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "bus_monitor_print.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "edgepose/codec/can_pose_codec.hpp"
#include "edgepose/codec/mavlink_frame.hpp"
#include "edgepose/codec/modbus_register_map.hpp"
#include "edgepose/core/time.hpp"
#include "edgepose/hal/socketcan/udp_can_bus.hpp"
#include "json_line.hpp"
#if EDGEPOSE_HAVE_SOCKETCAN
#include "edgepose/hal/socketcan/socket_can_bus.hpp"
#endif
#if EDGEPOSE_HAVE_LIBMODBUS
#include "edgepose/hal/modbus/modbus_tcp_client.hpp"
#endif

namespace edgepose::tools {

namespace {

namespace bm = bus_monitor;
namespace mav = codec::mavlink;

constexpr std::int64_t kSliceNs = 100 * core::kNsPerMs;  // how often a wait looks at the stop flag

std::atomic<bool> g_stop{false};
extern "C" void on_monitor_signal(int) { g_stop.store(true); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_monitor_signal;  // no SA_RESTART: a signal also cuts a wait short
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

constexpr const char* kUsage =
    "usage: edgepose bus-monitor modbus --address A [--port 502] [--unit 1] [--base 0] [--count N]\n"
    "                                  [--period-ms 200] [--timeout-ms 500] [--json]\n"
    "       edgepose bus-monitor can (--udp-port P [--bind 127.0.0.1] | --interface can0) [--node 1]\n"
    "                                  [--count N] [--timeout-ms T] [--json]\n"
    "       edgepose bus-monitor mavlink --udp-port P [--bind 127.0.0.1] [--count N] [--timeout-ms T] [--json]\n";

constexpr const char* kHelp =
    "\n"
    "Decodes what a robot cell sees on its buses, one line per item (--json: one JSON object per line),\n"
    "and a final summary line with the counts of what could not be decoded.\n"
    "  modbus   reads the edgepose register map (docs/register-map.md) from a Modbus TCP server, one read\n"
    "           of the whole map every --period-ms, decoded with the map's own encoding register; refuses\n"
    "           a server whose magic register (base + 4) is not 0x4550. --timeout-ms: per request.\n"
    "  can      receives the CAN pose frames and heartbeats of node --node (docs/can.md): CAN-over-UDP\n"
    "           on --udp-port, or a SocketCAN interface; prints each complete pose set and heartbeat,\n"
    "           counts torn sets, malformed frames and corrupt datagrams.\n"
    "  mavlink  receives MAVLink 2 on a UDP port (docs/mavlink.md); prints HEARTBEAT, ODOMETRY and\n"
    "           VISION_POSITION_ESTIMATE, counts checksum errors, unknown ids and skipped bytes.\n"
    "--count N stops after N items (0, the default: until SIGINT/SIGTERM). --timeout-ms T (can,\n"
    "mavlink) fails when T ms pass without an item (0, the default: wait forever).\n"
    "Exit 0 at --count or on a signal, 1 when the bus failed or stayed silent, 2 on a usage error.";

/// A usage error: one line on stderr, exit 2.
int usage_error(const char* bus, const std::string& message) {
  std::fprintf(stderr, "edgepose bus-monitor%s%s: %s\n", bus[0] != '\0' ? " " : "", bus, message.c_str());
  return kExitUsage;
}

/// A runtime failure: one line on stderr, exit 1.
[[gnu::format(printf, 2, 3)]] int failure(const char* bus, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "edgepose bus-monitor %s: %s\n", bus, buf);
  return kExitFailure;
}

/// Reads option `name` as a whole number in [lo, hi] into `out` (untouched when absent).
/// Returns false and sets `error` when the value is not one.
bool read_number(const CliArgs& args, const char* name, std::uint64_t lo, std::uint64_t hi, std::uint64_t& out,
                 std::string& error) {
  const auto v = args.option(name);
  if (!v) return true;
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(v->c_str(), &end, 10);
  if (v->empty() || (*v)[0] == '-' || end == v->c_str() || *end != '\0' || errno == ERANGE || n < lo || n > hi) {
    error = std::string(name) + ": expected a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) +
            ", got '" + *v + "'";
    return false;
  }
  out = n;
  return true;
}

/// Options every bus has.
struct Common {
  std::uint64_t count = 0;       ///< items to print; 0: until a signal
  std::uint64_t timeout_ms = 0;  ///< can/mavlink: silence allowed; modbus: per request
  bool json = false;
};

void print_line(const std::string& line) {
  std::fputs(line.c_str(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);  // a monitor is read live (or through a pipe)
}

std::string error_text(const core::Error& e) {
  char buf[320];
  return std::string(core::format_error(e, buf, sizeof buf));
}

/// Waits until `deadline_ns` (host monotonic) or a stop signal.
[[maybe_unused]] void sleep_until(std::int64_t deadline_ns) {  // modbus only
  while (!g_stop.load()) {
    const std::int64_t left = deadline_ns - core::monotonic_now_ns();
    if (left <= 0) return;
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min(left, kSliceNs)));
  }
}

// ---------------------------------------------------------------------------------- modbus

int monitor_modbus(const CliArgs& args, const Common& common) {
  std::string error;
  std::uint64_t port = 502;
  std::uint64_t unit = 1;
  std::uint64_t base = 0;
  std::uint64_t period_ms = 200;
  constexpr std::uint64_t kMaxBase = 65536 - 52;  // the largest map (float32/int32) must fit below 65536
  if (!read_number(args, "--port", 1, 65535, port, error) || !read_number(args, "--unit", 0, 255, unit, error) ||
      !read_number(args, "--base", 0, kMaxBase, base, error) ||
      !read_number(args, "--period-ms", 0, 3'600'000, period_ms, error)) {
    return usage_error("modbus", error);
  }
  if (!args.option("--address")) return usage_error("modbus", "--address A (the Modbus TCP server, IPv4) is required");
#if EDGEPOSE_HAVE_LIBMODBUS
  const std::uint64_t timeout_ms = common.timeout_ms == 0 ? 500 : common.timeout_ms;
  const std::string address = *args.option("--address");
  hal::modbus::ModbusTcpClient::Config c;
  c.host = address;
  c.port = static_cast<std::uint16_t>(port);
  c.unit_id = static_cast<std::uint8_t>(unit);
  c.register_count = 52;  // our window: the largest map, from --base on
  c.remote_base_address = static_cast<std::uint16_t>(base);
  c.response_timeout_ns = static_cast<std::int64_t>(timeout_ms) * core::kNsPerMs;
  hal::modbus::ModbusTcpClient client(c);
  if (auto s = client.configure(); !s) {
    return s.error().code == core::Errc::invalid_config ? usage_error("modbus", error_text(s.error()))
                                                        : failure("modbus", "%s", error_text(s.error()).c_str());
  }
  if (auto s = client.start(); !s) return failure("modbus", "%s", error_text(s.error()).c_str());
  std::array<std::uint16_t, 52> regs{};
  const std::uint16_t base16 = static_cast<std::uint16_t>(base);
  auto read = [&](std::uint16_t count) -> core::Status { return client.read_registers(0, std::span(regs.data(), count)); };

  // The identity block first (offsets 0..7): is this an edgepose map, and how is it encoded?
  if (auto s = read(codec::reg::kEncoding + 1); !s) {
    return failure("modbus", "cannot read registers %u..%u of %s:%u unit %u: %s", base16, base16 + codec::reg::kEncoding,
                   address.c_str(), static_cast<unsigned>(port), static_cast<unsigned>(unit), error_text(s.error()).c_str());
  }
  std::optional<codec::RegisterMapConfig> config;
  std::uint16_t descriptor = 0;
  // Checks the identity registers in `regs`; on a problem prints it and returns false.
  auto check_identity = [&]() -> bool {
    if (regs[codec::reg::kMagic] != codec::reg::kMagicValue) {
      failure("modbus", "register %u reads 0x%04X, not 0x%04X: not an edgepose register map (check --base and --unit)",
              base16 + codec::reg::kMagic, regs[codec::reg::kMagic], codec::reg::kMagicValue);
      return false;
    }
    if (regs[codec::reg::kMapVersion] != codec::reg::kMapVersionValue) {
      failure("modbus", "map version %u, this monitor decodes version %u", regs[codec::reg::kMapVersion],
              codec::reg::kMapVersionValue);
      return false;
    }
    if (!config || regs[codec::reg::kEncoding] != descriptor) {
      descriptor = regs[codec::reg::kEncoding];
      config = codec::decode_encoding_descriptor(descriptor);
      if (!config) {
        failure("modbus", "encoding register %u reads 0x%04X, which no encoder writes", base16 + codec::reg::kEncoding,
                descriptor);
        return false;
      }
    }
    return true;
  };
  if (!check_identity()) return kExitFailure;

  std::uint64_t items = 0;
  std::int64_t next_ns = core::monotonic_now_ns();
  while (!g_stop.load()) {
    const std::uint16_t count = codec::register_count(*config);
    if (auto s = read(count); !s) {
      if (g_stop.load()) break;
      return failure("modbus", "cannot read registers %u..%u of %s:%u unit %u: %s", base16, base16 + count - 1,
                     address.c_str(), static_cast<unsigned>(port), static_cast<unsigned>(unit), error_text(s.error()).c_str());
    }
    const std::uint16_t before = descriptor;
    if (!check_identity()) return kExitFailure;
    if (descriptor != before) continue;  // the encoding changed under us: read again with the new size
    const std::span<const std::uint16_t> map(regs.data(), count);
    const codec::CellOutput out = codec::decode_output(map, *config);
    print_line(bm::modbus_line(out, regs[codec::reg::kStatus], *config, common.json));
    if (common.count != 0 && ++items >= common.count) break;
    next_ns += static_cast<std::int64_t>(period_ms) * core::kNsPerMs;
    sleep_until(next_ns);
  }
  const hal::ModbusStats st = client.stats();
  if (common.json) {
    JsonLine j;
    j.add("type", "summary").add("reads", st.reads).add("errors", st.errors).add("reconnects", st.reconnects)
        .add("end", g_stop.load() ? "signal" : "count");
    print_line(j.str());
  } else {
    char buf[160];
    std::snprintf(buf, sizeof buf, "summary: %llu reads, %llu errors, %llu reconnects",
                  static_cast<unsigned long long>(st.reads), static_cast<unsigned long long>(st.errors),
                  static_cast<unsigned long long>(st.reconnects));
    print_line(buf);
  }
  return kExitOk;
#else
  (void)common;
  return usage_error("modbus", "not built in this binary: needs libmodbus (libmodbus-dev, EDGEPOSE_WITH_LIBMODBUS)");
#endif
}

// ------------------------------------------------------------------------------------- can

struct CanSummary {
  std::uint64_t frames = 0;
  std::uint64_t pose_sets = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t other_frames = 0;  ///< frames of other ids (other nodes, other traffic)
  std::uint64_t corrupt = 0;       ///< receive() said corrupt_data (malformed CAN-over-UDP datagrams)
};

int monitor_can(const CliArgs& args, const Common& common) {
  std::string error;
  std::uint64_t node = 1;
  std::uint64_t udp_port = 0;
  if (!read_number(args, "--node", 1, 127, node, error) || !read_number(args, "--udp-port", 1, 65535, udp_port, error)) {
    return usage_error("can", error);
  }
  const bool udp = args.option("--udp-port").has_value();
  const bool socketcan = args.option("--interface").has_value();
  if (udp == socketcan) return usage_error("can", "give one of --udp-port P (CAN over UDP) or --interface IF (SocketCAN)");
  if (socketcan && args.option("--bind")) return usage_error("can", "--bind goes with --udp-port, not --interface");

  std::unique_ptr<hal::CanBus> bus;
  std::string where;
  if (udp) {
    hal::socketcan::UdpCanBus::Config c;
    c.bind_address = args.option("--bind").value_or("127.0.0.1");
    c.bind_port = static_cast<std::uint16_t>(udp_port);
    where = c.bind_address + ":" + std::to_string(udp_port);
    bus = std::make_unique<hal::socketcan::UdpCanBus>(std::move(c));
  } else {
#if EDGEPOSE_HAVE_SOCKETCAN
    hal::socketcan::SocketCanBus::Config c;
    c.interface = *args.option("--interface");
    where = c.interface;
    bus = std::make_unique<hal::socketcan::SocketCanBus>(std::move(c));
#else
    return usage_error("can", "--interface: SocketCAN is not built in this binary (EDGEPOSE_WITH_SOCKETCAN)");
#endif
  }
  if (auto s = bus->configure(); !s) {
    return s.error().code == core::Errc::invalid_config ? usage_error("can", error_text(s.error()))
                                                        : failure("can", "%s: %s", where.c_str(), error_text(s.error()).c_str());
  }
  if (auto s = bus->start(); !s) return failure("can", "%s: %s", where.c_str(), error_text(s.error()).c_str());

  codec::CanPoseLayout layout;
  layout.node_id = static_cast<std::uint8_t>(node);
  codec::CanPoseDecoder decoder(layout);
  CanSummary sum;
  const std::int64_t timeout_ns = static_cast<std::int64_t>(common.timeout_ms) * core::kNsPerMs;
  std::int64_t last_item_ns = core::monotonic_now_ns();
  std::uint64_t items = 0;
  bool done = false;
  while (!done && !g_stop.load()) {
    const std::uint64_t bus_off_before = bus->stats().bus_off;
    core::Result<hal::CanFrame> r = bus->receive(kSliceNs);
    if (!r) {
      const core::Errc code = r.error().code;
      if (code == core::Errc::corrupt_data) {
        ++sum.corrupt;
      } else if (code == core::Errc::disconnected && bus->stats().bus_off > bus_off_before) {
        // A bus-off error frame: counted by the bus, shown in the summary; keep listening.
      } else if (code != core::Errc::timeout) {
        return failure("can", "%s: %s", where.c_str(), error_text(r.error()).c_str());
      }
      if (timeout_ns > 0 && core::monotonic_now_ns() - last_item_ns >= timeout_ns) {
        return failure("can", "no pose set or heartbeat of node %u on %s within %llu ms (%llu frames, %llu corrupt, "
                       "%llu torn sets, %llu malformed frames)", layout.node_id, where.c_str(),
                       static_cast<unsigned long long>(common.timeout_ms), static_cast<unsigned long long>(sum.frames),
                       static_cast<unsigned long long>(sum.corrupt), static_cast<unsigned long long>(decoder.torn_sets()),
                       static_cast<unsigned long long>(decoder.malformed_frames()));
      }
      continue;
    }
    ++sum.frames;
    bool item = false;
    if (const auto hb = codec::decode_heartbeat(*r, layout)) {
      ++sum.heartbeats;
      print_line(bm::can_heartbeat_line(*hb, layout.node_id, common.json));
      item = true;
    } else {
      switch (decoder.feed(*r)) {
        case codec::CanPoseDecoder::Outcome::complete:
          ++sum.pose_sets;
          print_line(bm::can_pose_line(decoder.reading(), layout.node_id,
                                       {decoder.torn_sets(), decoder.malformed_frames()}, common.json));
          item = true;
          break;
        case codec::CanPoseDecoder::Outcome::ignored: ++sum.other_frames; break;
        default: break;  // partial, torn, malformed: counted by the decoder
      }
    }
    if (item) {
      last_item_ns = core::monotonic_now_ns();
      done = common.count != 0 && ++items >= common.count;
    }
  }
  const hal::CanStats st = bus->stats();
  if (common.json) {
    JsonLine j;
    j.add("type", "summary").add("frames", sum.frames).add("pose_sets", sum.pose_sets).add("heartbeats", sum.heartbeats)
        .add("other_frames", sum.other_frames).add("torn_sets", decoder.torn_sets())
        .add("malformed_frames", decoder.malformed_frames()).add("corrupt", sum.corrupt)
        .add("error_frames", st.error_frames).add("bus_off", st.bus_off).add("end", done ? "count" : "signal");
    print_line(j.str());
  } else {
    char buf[256];
    std::snprintf(buf, sizeof buf, "summary: %llu frames, %llu pose sets, %llu heartbeats, %llu other, %llu torn sets, "
                  "%llu malformed frames, %llu corrupt, %llu error frames, %llu bus-off",
                  static_cast<unsigned long long>(sum.frames), static_cast<unsigned long long>(sum.pose_sets),
                  static_cast<unsigned long long>(sum.heartbeats), static_cast<unsigned long long>(sum.other_frames),
                  static_cast<unsigned long long>(decoder.torn_sets()),
                  static_cast<unsigned long long>(decoder.malformed_frames()), static_cast<unsigned long long>(sum.corrupt),
                  static_cast<unsigned long long>(st.error_frames), static_cast<unsigned long long>(st.bus_off));
    print_line(buf);
  }
  (void)bus->stop();
  return kExitOk;
}

// --------------------------------------------------------------------------------- mavlink

/// A bound, unconnected IPv4 UDP socket: every sender's datagrams arrive (UdpChannel, the
/// sink's channel, is connect()ed to one peer, which a monitor does not know in advance).
class UdpReceiver {
 public:
  ~UdpReceiver() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// Errors: invalid_config (not an IPv4 address), io_error (socket, bind).
  core::Status open(const std::string& address, std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
      return core::fail(core::make_error(core::Errc::invalid_config, "bus-monitor", "--bind: '%s' is not an IPv4 address",
                                         address.c_str()));
    }
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return core::fail(core::make_sys_error(core::Errc::io_error, errno, "bus-monitor", "socket"));
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
      return core::fail(core::make_sys_error(core::Errc::io_error, errno, "bus-monitor", "bind %s:%u", address.c_str(),
                                             static_cast<unsigned>(port)));
    }
    return {};
  }
  /// One datagram, or 0 bytes when none came within timeout_ns (or a signal cut the wait).
  /// Errors: io_error.
  core::Result<std::size_t> receive(std::span<std::uint8_t> out, std::int64_t timeout_ns) {
    pollfd p{fd_, POLLIN, 0};
    const int n = ::poll(&p, 1, static_cast<int>(timeout_ns / core::kNsPerMs));
    if (n < 0) {
      if (errno == EINTR) return std::size_t{0};
      return core::fail(core::make_sys_error(core::Errc::io_error, errno, "bus-monitor", "poll"));
    }
    if (n == 0) return std::size_t{0};
    const ssize_t got = ::recv(fd_, out.data(), out.size(), MSG_DONTWAIT);
    if (got < 0) {
      if (errno == EAGAIN || errno == EINTR || errno == ECONNREFUSED) return std::size_t{0};
      return core::fail(core::make_sys_error(core::Errc::io_error, errno, "bus-monitor", "recv"));
    }
    return static_cast<std::size_t>(got);
  }

 private:
  int fd_ = -1;
};

int monitor_mavlink(const CliArgs& args, const Common& common) {
  std::string error;
  std::uint64_t udp_port = 0;
  if (!read_number(args, "--udp-port", 1, 65535, udp_port, error)) return usage_error("mavlink", error);
  if (!args.option("--udp-port")) return usage_error("mavlink", "--udp-port P is required");
  const std::string bind = args.option("--bind").value_or("127.0.0.1");
  UdpReceiver socket;
  if (auto s = socket.open(bind, static_cast<std::uint16_t>(udp_port)); !s) {
    return s.error().code == core::Errc::invalid_config ? usage_error("mavlink", std::string(s.error().message()))
                                                        : failure("mavlink", "%s", error_text(s.error()).c_str());
  }
  mav::Parser parser;
  std::array<std::uint8_t, 65536> datagram{};
  std::uint64_t datagrams = 0;
  std::uint64_t bytes = 0;
  std::uint64_t items = 0;
  bool done = false;
  const std::int64_t timeout_ns = static_cast<std::int64_t>(common.timeout_ms) * core::kNsPerMs;
  std::int64_t last_item_ns = core::monotonic_now_ns();
  while (!done && !g_stop.load()) {
    auto got = socket.receive(datagram, kSliceNs);
    if (!got) return failure("mavlink", "%s", error_text(got.error()).c_str());
    if (*got > 0) {
      ++datagrams;
      bytes += *got;
      std::span<const std::uint8_t> in(datagram.data(), *got);
      while (!in.empty() && !done) {
        in = in.subspan(parser.write(in));
        while (const mav::Frame* f = parser.next()) {
          const auto message = mav::unpack(f->header.msgid, f->payload.view());
          if (!message) continue;  // a verified frame of an id we know but do not decode (none today)
          print_line(bm::mavlink_line(f->header, *message, common.json));
          last_item_ns = core::monotonic_now_ns();
          if (common.count != 0 && ++items >= common.count) {
            done = true;
            break;
          }
        }
      }
      if (done) break;
    }
    if (timeout_ns > 0 && core::monotonic_now_ns() - last_item_ns >= timeout_ns) {
      const mav::ParserStats& ps = parser.stats();
      return failure("mavlink", "no MAVLink message on %s:%llu within %llu ms (%llu datagrams, %llu bad crc, %llu unknown "
                     "ids, %llu skipped bytes)", bind.c_str(), static_cast<unsigned long long>(udp_port),
                     static_cast<unsigned long long>(common.timeout_ms), static_cast<unsigned long long>(datagrams),
                     static_cast<unsigned long long>(ps.bad_crc), static_cast<unsigned long long>(ps.unknown_id),
                     static_cast<unsigned long long>(ps.skipped_bytes));
    }
  }
  const mav::ParserStats& ps = parser.stats();
  if (common.json) {
    JsonLine j;
    j.add("type", "summary").add("datagrams", datagrams).add("bytes", bytes).add("frames", ps.frames)
        .add("bad_crc", ps.bad_crc).add("unknown_id", ps.unknown_id).add("bad_flags", ps.bad_flags)
        .add("skipped_bytes", ps.skipped_bytes).add("signed_frames", ps.signed_frames)
        .add("end", done ? "count" : "signal");
    print_line(j.str());
  } else {
    char buf[256];
    std::snprintf(buf, sizeof buf, "summary: %llu datagrams, %llu bytes, %llu frames, %llu bad crc, %llu unknown ids, "
                  "%llu bad flags, %llu skipped bytes, %llu signed (not verified)",
                  static_cast<unsigned long long>(datagrams), static_cast<unsigned long long>(bytes),
                  static_cast<unsigned long long>(ps.frames), static_cast<unsigned long long>(ps.bad_crc),
                  static_cast<unsigned long long>(ps.unknown_id), static_cast<unsigned long long>(ps.bad_flags),
                  static_cast<unsigned long long>(ps.skipped_bytes), static_cast<unsigned long long>(ps.signed_frames));
    print_line(buf);
  }
  return kExitOk;
}

}  // namespace

int cmd_bus_monitor(int argc, char** argv) {
  install_signal_handlers();  // first: a signal during set-up must still end with a summary, not kill
  const std::string bus = argc >= 3 ? argv[2] : "";
  if (bus == "--help" || bus == "-h") {
    std::printf("%s%s\n", kUsage, kHelp);
    return kExitOk;
  }
  if (bus.empty()) return usage_error("", "name a bus: modbus, can or mavlink (edgepose bus-monitor --help)");
  std::set<std::string> options = {"--count", "--timeout-ms"};
  if (bus == "modbus") {
    options.insert({"--address", "--port", "--unit", "--base", "--period-ms"});
  } else if (bus == "can") {
    options.insert({"--udp-port", "--bind", "--interface", "--node"});
  } else if (bus == "mavlink") {
    options.insert({"--udp-port", "--bind"});
  } else {
    return usage_error("", "unknown bus '" + bus + "' (modbus, can or mavlink)");
  }
  const CliArgs args(argc, argv, 3, {"--json", "--help"}, options);
  const char* name = bus.c_str();
  if (args.flag("--help")) {
    std::printf("%s%s\n", kUsage, kHelp);
    return kExitOk;
  }
  if (!args.error().empty()) return usage_error(name, args.error());
  if (!args.positionals().empty()) return usage_error(name, "unexpected argument '" + args.positionals().front() + "'");
  Common common;
  common.json = args.flag("--json");
  std::string error;
  if (!read_number(args, "--count", 0, UINT64_MAX, common.count, error) ||
      !read_number(args, "--timeout-ms", 0, 86'400'000, common.timeout_ms, error)) {
    return usage_error(name, error);
  }
  if (bus == "modbus") return monitor_modbus(args, common);
  if (bus == "can") return monitor_can(args, common);
  return monitor_mavlink(args, common);
}

}  // namespace edgepose::tools

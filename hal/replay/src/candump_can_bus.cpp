// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/replay/candump_can_bus.hpp"

#include <cerrno>
#include <charconv>
#include <fstream>

#include "edgepose/core/time.hpp"

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
constexpr std::uint32_t kCanErrFlag = 0x20000000U;  // linux/can.h CAN_ERR_FLAG

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

core::Error malformed(std::string_view line, const char* why) {
  return make_error(Errc::corrupt_data, "candump", "%s in line '%.*s'", why, static_cast<int>(std::min<std::size_t>(line.size(), 60)),
                    line.data());
}
}  // namespace

core::Result<CandumpRecord> parse_candump_line(std::string_view line) noexcept {
  CandumpRecord rec;
  // "(seconds.micros)"
  if (line.size() < 3 || line.front() != '(') return fail(malformed(line, "no '(time)'"));
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return fail(malformed(line, "no ')'"));
  const auto [tend, terr] = std::from_chars(line.data() + 1, line.data() + close, rec.t_log_s);
  if (terr != std::errc{} || tend != line.data() + close) return fail(malformed(line, "bad time stamp"));
  // " iface "
  std::size_t pos = line.find_first_not_of(' ', close + 1);
  const std::size_t iface_end = pos == std::string_view::npos ? pos : line.find(' ', pos);
  if (iface_end == std::string_view::npos) return fail(malformed(line, "no interface and frame"));
  pos = line.find_first_not_of(' ', iface_end);
  if (pos == std::string_view::npos) return fail(malformed(line, "no frame"));
  std::string_view frame = line.substr(pos);
  while (!frame.empty() && (frame.back() == '\r' || frame.back() == ' ')) frame.remove_suffix(1);
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos || hash == 0) return fail(malformed(line, "no 'id#data'"));
  if (hash + 1 < frame.size() && frame[hash + 1] == '#') return fail(malformed(line, "CAN FD frames are unsupported"));
  if (hash != 3 && hash != 8) return fail(malformed(line, "id must have 3 or 8 hex digits"));
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int d = hex_digit(frame[i]);
    if (d < 0) return fail(malformed(line, "bad hex in id"));
    id = id << 4 | static_cast<std::uint32_t>(d);
  }
  rec.frame.extended = hash == 8;
  rec.error_frame = (id & kCanErrFlag) != 0;
  rec.frame.id = id & (rec.frame.extended ? 0x1FFFFFFFU : 0x7FFU);
  std::string_view data = frame.substr(hash + 1);
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    rec.frame.remote = true;
    return rec;
  }
  if (data.size() % 2 != 0 || data.size() > 16) return fail(malformed(line, "payload must be 0-8 whole bytes"));
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex_digit(data[i]);
    const int lo = hex_digit(data[i + 1]);
    if (hi < 0 || lo < 0) return fail(malformed(line, "bad hex in payload"));
    rec.frame.data[i / 2] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  rec.frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  return rec;
}

CandumpCanBus::~CandumpCanBus() {
  if (tx_file_ != nullptr) std::fclose(tx_file_);
}

core::Status CandumpCanBus::on_configure() {
  records_.clear();
  rx_position_ = 0;
  if (!config_.rx_log.empty()) {
    std::ifstream in(config_.rx_log);
    if (!in) return fail(make_error(Errc::not_found, "candump", "%s: cannot open", config_.rx_log.c_str()));
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
      if (line.empty()) continue;
      auto rec = parse_candump_line(line);
      if (!rec) {
        return fail(make_error(Errc::corrupt_data, "candump", "%s:%zu: %s", config_.rx_log.c_str(), number,
                               rec.error().message().data()));
      }
      records_.push_back(*rec);
    }
  }
  if (!config_.tx_log.empty()) {
    if (tx_file_ != nullptr) std::fclose(tx_file_);
    tx_file_ = std::fopen(config_.tx_log.c_str(), "w");
    if (tx_file_ == nullptr) {
      return fail(core::make_sys_error(Errc::io_error, errno, "candump", "%s: cannot create", config_.tx_log.c_str()));
    }
  }
  return {};
}

void CandumpCanBus::on_stop() noexcept {
  if (tx_file_ != nullptr) std::fflush(tx_file_);
}

core::Status CandumpCanBus::on_send(const CanFrame& frame, std::int64_t /*timeout_ns*/) noexcept {
  if (tx_file_ != nullptr) {
    const std::int64_t t = core::monotonic_now_ns();
    char payload[17] = {};
    for (std::uint8_t i = 0; i < frame.dlc; ++i) std::snprintf(payload + 2 * i, 3, "%02X", frame.data[i]);
    const int n = frame.extended
                      ? std::fprintf(tx_file_, "(%lld.%06lld) %s %08X#%s\n", static_cast<long long>(t / core::kNsPerS),
                                     static_cast<long long>(t % core::kNsPerS / 1000), config_.interface_name.c_str(),
                                     frame.id, frame.remote ? "R" : payload)
                      : std::fprintf(tx_file_, "(%lld.%06lld) %s %03X#%s\n", static_cast<long long>(t / core::kNsPerS),
                                     static_cast<long long>(t % core::kNsPerS / 1000), config_.interface_name.c_str(),
                                     frame.id, frame.remote ? "R" : payload);
    if (n < 0) {
      ++stats_.tx_errors;
      return fail(core::make_sys_error(Errc::io_error, errno, "candump", "%s: write failed", config_.tx_log.c_str()));
    }
  }
  ++stats_.tx;
  return {};
}

core::Result<CanFrame> CandumpCanBus::on_receive(std::int64_t /*timeout_ns*/) noexcept {
  if (config_.rx_log.empty()) {
    ++stats_.timeouts;
    return fail(make_error(Errc::timeout, "candump", "no rx log configured"));
  }
  while (rx_position_ < records_.size()) {
    const CandumpRecord& rec = records_[rx_position_++];
    if (rec.error_frame) {
      ++stats_.error_frames;
      continue;  // counted, as SocketCAN reports them, but not handed on as data
    }
    ++stats_.rx;
    CanFrame frame = rec.frame;
    frame.t_host_ns = core::monotonic_now_ns();
    return frame;
  }
  return fail(make_error(Errc::end_of_stream, "candump", "%s: all frames played", config_.rx_log.c_str()));
}

}  // namespace edgepose::hal::replay

// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/modbus/modbus_tcp_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace edgepose::hal::modbus {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {
constexpr const char* kWhere = "modbus_tcp_server";
constexpr std::size_t kMaxClients = 64;
constexpr int kRecvRoundsPerPoll = 8;  // fairness: one chatty client cannot starve the others

void put16(std::uint8_t* out, std::uint16_t v) noexcept {
  out[0] = static_cast<std::uint8_t>(v >> 8);
  out[1] = static_cast<std::uint8_t>(v & 0xFF);
}
}  // namespace

ModbusTcpServer::ModbusTcpServer(Config config) : config_(std::move(config)) {}

ModbusTcpServer::~ModbusTcpServer() { close_all(); }

ModbusTcpServer::Detail ModbusTcpServer::detail() const noexcept {
  return {exceptions_sent_.load(), frames_dropped_.load(), clients_refused_.load(), clients_idle_closed_.load(),
          clients_framing_closed_.load()};
}

core::Status ModbusTcpServer::on_configure() {
  close_all();
  if (config_.max_clients == 0 || config_.max_clients > kMaxClients) {
    return fail(make_error(Errc::invalid_config, kWhere, "max_clients %zu outside [1, %zu]", config_.max_clients, kMaxClients));
  }
  in_addr probe{};
  if (::inet_pton(AF_INET, config_.bind_address.c_str(), &probe) != 1) {
    return fail(make_error(Errc::invalid_config, kWhere, "bind_address '%s' is not an IPv4 address",
                           config_.bind_address.c_str()));
  }
  EDGEPOSE_TRY(bank_.configure({config_.register_count, config_.writable_first, config_.writable_count, config_.unit_id,
                                  config_.accept_unit_ff},
                                 kWhere));
  clients_.assign(config_.max_clients, Client{});
  pollfds_.assign(config_.max_clients + 1, pollfd{});
  poll_client_.assign(config_.max_clients, 0);
  return {};
}

core::Status ModbusTcpServer::on_start() {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(config_.port);
  (void)::inet_pton(AF_INET, config_.bind_address.c_str(), &address.sin_addr);  // checked in configure()
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) return fail(make_sys_error(Errc::io_error, errno, kWhere, "socket()"));
  const int one = 1;
  (void)::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(listen_fd_, static_cast<int>(config_.max_clients)) != 0) {
    const int err = errno;
    close_all();
    return fail(make_sys_error(Errc::io_error, err, kWhere, "listen on %s:%u", config_.bind_address.c_str(),
                               unsigned{config_.port}));
  }
  socklen_t length = sizeof address;
  if (::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    const int err = errno;
    close_all();
    return fail(make_sys_error(Errc::io_error, err, kWhere, "getsockname"));
  }
  bound_port_ = ntohs(address.sin_port);
  return {};
}

void ModbusTcpServer::on_stop() noexcept { close_all(); }

void ModbusTcpServer::close_client(Client& client) noexcept {
  if (client.fd >= 0) {
    ::close(client.fd);
    --clients_open_;
  }
  client.fd = -1;
  client.used = 0;
}

void ModbusTcpServer::close_all() noexcept {
  for (Client& c : clients_) close_client(c);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
}

core::Status ModbusTcpServer::on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept {
  return counters_.count(bank_.write(address, values, "modbus_tcp_server write"), counters_.writes);
}

core::Status ModbusTcpServer::on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept {
  return counters_.count(bank_.read(address, out, "modbus_tcp_server read"), counters_.reads);
}

core::Status ModbusTcpServer::on_poll(std::int64_t timeout_ns) noexcept {
  if (listen_fd_ < 0) return fail(make_error(Errc::invalid_state, kWhere, "not listening: start() failed"));
  pollfds_[0] = {listen_fd_, POLLIN, 0};
  std::size_t n = 1;
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    if (clients_[i].fd < 0) continue;
    poll_client_[n - 1] = i;
    pollfds_[n++] = {clients_[i].fd, POLLIN, 0};
  }
  const std::int64_t wait_ns = timeout_ns < 0 ? 0 : timeout_ns;
  const timespec wait{static_cast<time_t>(wait_ns / core::kNsPerS), static_cast<long>(wait_ns % core::kNsPerS)};
  const int ready = ::ppoll(pollfds_.data(), n, &wait, nullptr);
  if (ready < 0) {
    if (errno == EINTR) return {};
    LinkCounters::bump(counters_.errors);
    return fail(make_sys_error(Errc::io_error, errno, kWhere, "poll"));
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (pollfds_[k].revents != 0) service(clients_[poll_client_[k - 1]]);
  }
  if (pollfds_[0].revents & POLLIN) accept_clients();
  if (config_.idle_timeout_ns > 0) {
    const std::int64_t now = core::monotonic_now_ns();
    for (Client& c : clients_) {
      if (c.fd >= 0 && now - c.last_activity_ns > config_.idle_timeout_ns) {
        ++clients_idle_closed_;
        close_client(c);
      }
    }
  }
  return {};
}

void ModbusTcpServer::accept_clients() noexcept {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNABORTED) {
        LinkCounters::bump(counters_.errors);
      }
      return;
    }
    Client* slot = nullptr;
    for (Client& c : clients_) {
      if (c.fd < 0) {
        slot = &c;
        break;
      }
    }
    if (slot == nullptr) {
      ++clients_refused_;  // counted first: a test that sees the close then reads the counter
      ::close(fd);
      continue;
    }
    const int one = 1;
    (void)::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // replies are single small segments
    slot->fd = fd;
    slot->used = 0;
    slot->last_activity_ns = core::monotonic_now_ns();
    ++clients_open_;
    LinkCounters::bump(counters_.reconnects);
  }
}

void ModbusTcpServer::service(Client& client) noexcept {
  for (int round = 0; round < kRecvRoundsPerPoll && client.fd >= 0; ++round) {
    const ssize_t got = ::recv(client.fd, client.in.data() + client.used, client.in.size() - client.used, MSG_DONTWAIT);
    if (got == 0) {  // orderly close by the peer
      close_client(client);
      return;
    }
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
      LinkCounters::bump(counters_.errors);  // reset, timeout: the peer is gone
      close_client(client);
      return;
    }
    client.used += static_cast<std::size_t>(got);
    client.last_activity_ns = core::monotonic_now_ns();
    // Several ADUs may have arrived in one segment, and the last one may be partial.
    std::size_t consumed = 0;
    while (client.fd >= 0) {
      const Decision d = check_tcp_adu({client.in.data() + consumed, client.used - consumed}, bank_.layout());
      if (d.verdict == Verdict::incomplete) break;
      if (!answer(client, d)) return;  // closed
      consumed += d.frame_bytes;
    }
    if (client.fd < 0) return;
    std::memmove(client.in.data(), client.in.data() + consumed, client.used - consumed);
    client.used -= consumed;
  }
}

bool ModbusTcpServer::answer(Client& client, const Decision& d) noexcept {
  std::size_t pdu_bytes = 0;
  switch (d.verdict) {
    case Verdict::drop:
      LinkCounters::bump(counters_.rejected);
      ++frames_dropped_;
      if (d.drop == DropReason::bad_protocol_id || d.drop == DropReason::bad_length) {
        ++clients_framing_closed_;  // no way to find the next frame boundary
        close_client(client);
        return false;
      }
      return true;
    case Verdict::exception:
      pdu_bytes = exception_pdu(d.function, d.exception, {out_.data() + kMbapHeaderBytes, kMaxPduBytes});
      LinkCounters::bump(counters_.rejected);
      ++exceptions_sent_;
      break;
    case Verdict::serve:
      pdu_bytes = bank_.serve(d.request, {out_.data() + kMbapHeaderBytes, kMaxPduBytes});
      LinkCounters::bump(counters_.peer_requests);
      break;
    case Verdict::incomplete: return true;
  }
  // MBAP (4.4.1): echo the transaction id, protocol 0, length = unit + PDU, echo the unit id.
  put16(out_.data(), d.transaction_id);
  put16(out_.data() + 2, 0);
  put16(out_.data() + 4, static_cast<std::uint16_t>(pdu_bytes + 1));
  out_[6] = d.unit_id;
  const std::size_t total = kMbapHeaderBytes + pdu_bytes;
  const ssize_t sent = ::send(client.fd, out_.data(), total, MSG_NOSIGNAL | MSG_DONTWAIT);
  if (sent != static_cast<ssize_t>(total)) {  // the peer stopped reading (buffer full) or is gone
    LinkCounters::bump(counters_.errors);
    close_client(client);
    return false;
  }
  return true;
}

}  // namespace edgepose::hal::modbus

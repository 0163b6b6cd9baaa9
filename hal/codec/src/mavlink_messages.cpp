// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/mavlink_messages.hpp"

#include <algorithm>
#include <bit>
#include <concepts>
#include <cstring>

namespace edgepose::codec::mavlink {

namespace {

// The unsigned integer of a field's size, to move its bits.
template <std::size_t Bytes> struct UintOf;
template <> struct UintOf<1> { using type = std::uint8_t; };
template <> struct UintOf<2> { using type = std::uint16_t; };
template <> struct UintOf<4> { using type = std::uint32_t; };
template <> struct UintOf<8> { using type = std::uint64_t; };

// crc_extra and lengths: tests/unit/mavlink_crc_test.cpp derives every crc_extra from the
// field list and every length from the field sizes, so these numbers are checked, not trusted.
constexpr std::array<MessageInfo, 3> kMessages{{
    {Heartbeat::kId, "HEARTBEAT", 50, 9, 9},
    {VisionPositionEstimate::kId, "VISION_POSITION_ESTIMATE", 158, 32, 117},
    {Odometry::kId, "ODOMETRY", 91, 230, 233},
}};

// Little-endian writer over a full-length payload (MAVLink is little-endian on the wire).
class Writer {
 public:
  explicit Writer(Payload& p) : p_(p) {}
  template <typename T>
  void put(T value) noexcept {
    static_assert(std::is_arithmetic_v<T>);
    using U = typename UintOf<sizeof(T)>::type;
    const U bits = std::bit_cast<U>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) p_.bytes[at_++] = static_cast<std::uint8_t>(bits >> (8 * i));
  }
  template <typename T, std::size_t N>
  void put(const std::array<T, N>& values) noexcept {
    for (const T v : values) put(v);
  }
  template <typename T>
  void operator()(const T& field) noexcept {
    put(field);
  }
  void finish() noexcept { p_.length = static_cast<std::uint8_t>(at_); }

 private:
  Payload& p_;
  std::size_t at_ = 0;
};

// Reader that yields zeros past the end of the received bytes (v2 zero-extension).
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  template <typename T>
  void get(T& value) noexcept {
    using U = typename UintOf<sizeof(T)>::type;
    U bits = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i, ++at_) {
      if (at_ < bytes_.size()) bits = static_cast<U>(bits | (static_cast<U>(bytes_[at_]) << (8 * i)));
    }
    value = std::bit_cast<T>(bits);
  }
  template <typename T, std::size_t N>
  void get(std::array<T, N>& values) noexcept {
    for (T& v : values) get(v);
  }
  template <typename T>
  void operator()(T& field) noexcept {
    get(field);
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

}  // namespace

const MessageInfo* find_message(std::uint32_t id) noexcept {
  for (const MessageInfo& m : kMessages) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

// Wire order (mavlink.io "Field Reordering"): base fields sorted by element size, largest
// first, stable for equal sizes; then extension fields in XML order.

// Packing and unpacking walk the same field list (wire_fields, one overload per message).
template <typename M>
Payload pack_message(const M& m) noexcept {
  Payload p;
  Writer w(p);
  wire_fields(m, w);
  w.finish();
  return p;
}

template <typename M>
M unpack_message(std::span<const std::uint8_t> payload) noexcept {
  M m;
  Reader r(payload);
  wire_fields(m, r);
  return m;
}

// Heartbeat's fields in wire order: the one list that packs and unpacks it.
template <typename M, typename Visit>
  requires std::same_as<std::remove_const_t<M>, Heartbeat>
void wire_fields(M& m, Visit& visit) noexcept {
  visit(m.custom_mode);
  visit(m.type);
  visit(m.autopilot);
  visit(m.base_mode);
  visit(m.system_status);
  visit(m.mavlink_version);
}

Payload pack(const Heartbeat& m) noexcept { return pack_message(m); }

Heartbeat unpack_heartbeat(std::span<const std::uint8_t> payload) noexcept {
  return unpack_message<Heartbeat>(payload);
}

// VisionPositionEstimate's fields in wire order: the one list that packs and unpacks it.
template <typename M, typename Visit>
  requires std::same_as<std::remove_const_t<M>, VisionPositionEstimate>
void wire_fields(M& m, Visit& visit) noexcept {
  visit(m.usec);
  visit(m.x);
  visit(m.y);
  visit(m.z);
  visit(m.roll);
  visit(m.pitch);
  visit(m.yaw);
  visit(m.covariance);     // extension
  visit(m.reset_counter);  // extension
}

Payload pack(const VisionPositionEstimate& m) noexcept { return pack_message(m); }

VisionPositionEstimate unpack_vision_position_estimate(std::span<const std::uint8_t> payload) noexcept {
  return unpack_message<VisionPositionEstimate>(payload);
}

// Odometry's fields in wire order: the one list that packs and unpacks it.
template <typename M, typename Visit>
  requires std::same_as<std::remove_const_t<M>, Odometry>
void wire_fields(M& m, Visit& visit) noexcept {
  visit(m.time_usec);
  visit(m.x);
  visit(m.y);
  visit(m.z);
  visit(m.q);
  visit(m.vx);
  visit(m.vy);
  visit(m.vz);
  visit(m.rollspeed);
  visit(m.pitchspeed);
  visit(m.yawspeed);
  visit(m.pose_covariance);
  visit(m.velocity_covariance);
  visit(m.frame_id);
  visit(m.child_frame_id);
  visit(m.reset_counter);   // extension
  visit(m.estimator_type);  // extension
  visit(m.quality);         // extension
}

Payload pack(const Odometry& m) noexcept { return pack_message(m); }

Odometry unpack_odometry(std::span<const std::uint8_t> payload) noexcept {
  return unpack_message<Odometry>(payload);
}

std::optional<Message> unpack(std::uint32_t id, std::span<const std::uint8_t> payload) noexcept {
  switch (id) {
    case Heartbeat::kId: return Message{unpack_heartbeat(payload)};
    case VisionPositionEstimate::kId: return Message{unpack_vision_position_estimate(payload)};
    case Odometry::kId: return Message{unpack_odometry(payload)};
    default: return std::nullopt;
  }
}

}  // namespace edgepose::codec::mavlink

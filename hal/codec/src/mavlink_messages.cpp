// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/mavlink_messages.hpp"

#include <algorithm>
#include <bit>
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

Payload pack(const Heartbeat& m) noexcept {
  Payload p;
  Writer w(p);
  w.put(m.custom_mode);
  w.put(m.type);
  w.put(m.autopilot);
  w.put(m.base_mode);
  w.put(m.system_status);
  w.put(m.mavlink_version);
  w.finish();
  return p;
}

Heartbeat unpack_heartbeat(std::span<const std::uint8_t> payload) noexcept {
  Heartbeat m;
  Reader r(payload);
  r.get(m.custom_mode);
  r.get(m.type);
  r.get(m.autopilot);
  r.get(m.base_mode);
  r.get(m.system_status);
  r.get(m.mavlink_version);
  return m;
}

Payload pack(const VisionPositionEstimate& m) noexcept {
  Payload p;
  Writer w(p);
  w.put(m.usec);
  w.put(m.x);
  w.put(m.y);
  w.put(m.z);
  w.put(m.roll);
  w.put(m.pitch);
  w.put(m.yaw);
  w.put(m.covariance);     // extension
  w.put(m.reset_counter);  // extension
  w.finish();
  return p;
}

VisionPositionEstimate unpack_vision_position_estimate(std::span<const std::uint8_t> payload) noexcept {
  VisionPositionEstimate m;
  Reader r(payload);
  r.get(m.usec);
  r.get(m.x);
  r.get(m.y);
  r.get(m.z);
  r.get(m.roll);
  r.get(m.pitch);
  r.get(m.yaw);
  r.get(m.covariance);
  r.get(m.reset_counter);
  return m;
}

Payload pack(const Odometry& m) noexcept {
  Payload p;
  Writer w(p);
  w.put(m.time_usec);
  w.put(m.x);
  w.put(m.y);
  w.put(m.z);
  w.put(m.q);
  w.put(m.vx);
  w.put(m.vy);
  w.put(m.vz);
  w.put(m.rollspeed);
  w.put(m.pitchspeed);
  w.put(m.yawspeed);
  w.put(m.pose_covariance);
  w.put(m.velocity_covariance);
  w.put(m.frame_id);
  w.put(m.child_frame_id);
  w.put(m.reset_counter);   // extension
  w.put(m.estimator_type);  // extension
  w.put(m.quality);         // extension
  w.finish();
  return p;
}

Odometry unpack_odometry(std::span<const std::uint8_t> payload) noexcept {
  Odometry m;
  Reader r(payload);
  r.get(m.time_usec);
  r.get(m.x);
  r.get(m.y);
  r.get(m.z);
  r.get(m.q);
  r.get(m.vx);
  r.get(m.vy);
  r.get(m.vz);
  r.get(m.rollspeed);
  r.get(m.pitchspeed);
  r.get(m.yawspeed);
  r.get(m.pose_covariance);
  r.get(m.velocity_covariance);
  r.get(m.frame_id);
  r.get(m.child_frame_id);
  r.get(m.reset_counter);
  r.get(m.estimator_type);
  r.get(m.quality);
  return m;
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

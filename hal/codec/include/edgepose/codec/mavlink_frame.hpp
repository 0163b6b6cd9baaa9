// SPDX-License-Identifier: Apache-2.0
/// MAVLink 2 framing: encoding one frame, and a byte-stream parser that checks, resyncs and counts.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "edgepose/codec/mavlink_messages.hpp"
#include "edgepose/core/result.hpp"

namespace edgepose::codec::mavlink {

// mavlink.io "Packet Serialization", MAVLink 2 packet format.
inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::size_t kHeaderBytes = 10;    ///< magic, len, incompat, compat, seq, sysid, compid, msgid[3]
inline constexpr std::size_t kChecksumBytes = 2;
inline constexpr std::size_t kSignatureBytes = 13;  ///< present when incompat_flags has kIncompatSigned
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + kChecksumBytes + kSignatureBytes;
inline constexpr std::uint8_t kIncompatSigned = 0x01;  ///< MAVLINK_IFLAG_SIGNED, the only incompat flag defined

struct FrameHeader {
  std::uint8_t incompat_flags = 0;
  std::uint8_t compat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 1;
  std::uint8_t compid = kMavCompIdVisualInertialOdometry;
  std::uint32_t msgid = 0;  ///< 24 bits
};

/// The payload length after v2 truncation: trailing zero bytes removed, at least one byte kept
/// (mavlink.io "Payload Truncation").
std::size_t truncated_length(std::span<const std::uint8_t> payload) noexcept;

/// Writes one unsigned MAVLink 2 frame: header, truncated payload, CRC-16/MCRF4XX over bytes
/// 1.. of the header and the payload, then crc_extra. Returns the frame size.
/// Errors: invalid_argument (msgid above 24 bits, signing flag set: we do not sign, payload
/// longer than 255 bytes, `out` shorter than the frame).
core::Result<std::size_t> encode_frame(const FrameHeader& header, std::span<const std::uint8_t> payload,
                                       std::uint8_t crc_extra, std::span<std::uint8_t> out) noexcept;

/// encode_frame for a known message: packs it and takes its id and crc_extra.
template <typename Msg>
core::Result<std::size_t> encode_message(FrameHeader header, const Msg& message, std::span<std::uint8_t> out) noexcept {
  header.msgid = Msg::kId;
  const Payload p = pack(message);
  return encode_frame(header, p.view(), find_message(Msg::kId)->crc_extra, out);
}

/// One verified frame as received: the payload is as long as it came (possibly truncated).
struct Frame {
  FrameHeader header;
  Payload payload;
  bool has_signature = false;  ///< the 13 signature bytes were present; they are NOT verified
};

/// Parser health: a frame candidate either becomes a frame or is counted once.
struct ParserStats {
  std::uint64_t frames = 0;          ///< verified frames handed out
  std::uint64_t bad_crc = 0;         ///< candidates of a known id whose checksum did not match
  std::uint64_t unknown_id = 0;      ///< frames of an id without a crc_extra here: skipped whole, unverified
  std::uint64_t bad_flags = 0;       ///< unknown incompat_flags: the frame cannot be delimited, dropped
  std::uint64_t skipped_bytes = 0;   ///< bytes outside any candidate (garbage, MAVLink 1 frames)
  std::uint64_t signed_frames = 0;   ///< frames that carried a signature (accepted, not verified)
};

/// Turns a byte stream (UDP datagrams, serial reads, split anywhere) into verified frames.
/// Fixed memory, no allocation, never throws. On a bad checksum or unknown flags it drops only
/// the magic byte and searches again from the next one, so a real frame hidden behind a false
/// start is still found. Frames of unknown ids are skipped whole (their checksum cannot be
/// checked without the id's crc_extra). Signatures are skipped, never checked.
class Parser {
 public:
  /// Stores up to the free space of bytes; returns how many it took (less than offered only
  /// when next() must be called first).
  std::size_t write(std::span<const std::uint8_t> bytes) noexcept;
  /// The next verified frame, or nullptr when more bytes are needed. The pointer is valid until
  /// the next call on the parser.
  const Frame* next() noexcept;
  /// write() and next() in a loop; calls on_frame(const Frame&) per frame.
  template <typename F>
  void feed(std::span<const std::uint8_t> bytes, F&& on_frame) {
    while (!bytes.empty()) {
      bytes = bytes.subspan(write(bytes));
      while (const Frame* f = next()) on_frame(*f);
    }
  }
  const ParserStats& stats() const noexcept { return stats_; }
  /// Bytes held that do not form a complete frame yet.
  std::size_t pending() const noexcept { return end_ - begin_; }

 private:
  std::array<std::uint8_t, 2 * kMaxFrameBytes> buffer_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  Frame frame_;
  ParserStats stats_;
};

}  // namespace edgepose::codec::mavlink

// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the MAVLink 2 parser on arbitrary bytes, fed in chunks whose sizes come
// from the input. With the top bit of the first byte set, the input is first wrapped into
// frames with valid checksums (so mutations reach payload decoding and frame boundaries, not
// only checksum rejection), with some bytes of the stream then flipped.
#include <cstddef>
#include <cstdint>

#include "edgepose/codec/mavlink_frame.hpp"

namespace mav = edgepose::codec::mavlink;

namespace {

constexpr std::uint32_t kIds[] = {mav::Heartbeat::kId, mav::VisionPositionEstimate::kId, mav::Odometry::kId, 76};
std::uint8_t stream[1 << 16];

// Cuts `data` into pieces (length from each piece's first byte) and frames each one.
std::size_t wrap_in_frames(const std::uint8_t* data, std::size_t size) {
  std::size_t out = 0;
  std::size_t at = 0;
  while (at < size && out + mav::kMaxFrameBytes <= sizeof stream) {
    const std::uint8_t selector = data[at++];
    const std::size_t len = selector % 250U;
    const std::size_t n = size - at < len ? size - at : len;
    mav::FrameHeader h;
    h.seq = static_cast<std::uint8_t>(out);
    h.msgid = kIds[selector % 4];
    const mav::MessageInfo* info = mav::find_message(h.msgid);
    auto written = mav::encode_frame(h, {data + at, n}, info != nullptr ? info->crc_extra : 152, {stream + out, sizeof stream - out});
    if (!written) __builtin_trap();
    out += *written;
    at += n;
    if ((selector & 0x40) != 0 && out > 0) stream[(out * 7) % out] ^= selector;  // corrupt one byte
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = std::size_t{data[0] & 0x7FU} + 1;  // 1 byte (slow UART) .. 128 bytes
  const std::uint8_t* bytes = data + 1;
  std::size_t count = size - 1;
  if ((data[0] & 0x80U) != 0) {
    count = wrap_in_frames(bytes, count);
    bytes = stream;
  }
  mav::Parser parser;
  std::uint64_t frames = 0;
  for (std::size_t at = 0; at < count; at += chunk) {
    const std::size_t n = count - at < chunk ? count - at : chunk;
    parser.feed({bytes + at, n}, [&](const mav::Frame& f) {
      ++frames;
      const mav::MessageInfo* info = mav::find_message(f.header.msgid);
      if (info == nullptr) __builtin_trap();  // unknown ids are never handed out
      // What was accepted re-encodes (unsigned) into a frame of the same payload.
      std::uint8_t out[mav::kMaxFrameBytes];
      mav::FrameHeader h = f.header;
      h.incompat_flags = 0;
      if (!mav::encode_frame(h, f.payload.view(), info->crc_extra, out)) __builtin_trap();
      if (!mav::unpack(f.header.msgid, f.payload.view())) __builtin_trap();
    });
  }
  if (parser.stats().frames != frames || parser.pending() > 2 * mav::kMaxFrameBytes) __builtin_trap();
  return 0;
}

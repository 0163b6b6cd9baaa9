// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the MAVLink 2 parser on arbitrary bytes, fed in chunks whose sizes come
// from the input, with every frame it accepts checked again and decoded.
#include <cstddef>
#include <cstdint>

#include "edgepose/codec/mavlink_crc.hpp"
#include "edgepose/codec/mavlink_frame.hpp"

namespace mav = edgepose::codec::mavlink;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the chunk size (1..256): single bytes as a slow UART, or datagrams.
  const std::size_t chunk = std::size_t{data[0]} + 1;
  mav::Parser parser;
  std::uint64_t frames = 0;
  for (std::size_t at = 1; at < size; at += chunk) {
    const std::size_t n = size - at < chunk ? size - at : chunk;
    parser.feed({data + at, n}, [&](const mav::Frame& f) {
      ++frames;
      const mav::MessageInfo* info = mav::find_message(f.header.msgid);
      if (info == nullptr || f.payload.length > mav::kMaxPayloadBytes) __builtin_trap();
      // Re-encode what was accepted: same payload and header give a frame the parser accepts.
      std::uint8_t out[mav::kMaxFrameBytes];
      mav::FrameHeader h = f.header;
      h.incompat_flags = 0;
      auto size_out = mav::encode_frame(h, f.payload.view(), info->crc_extra, out);
      if (!size_out) __builtin_trap();
      if (!mav::unpack(f.header.msgid, f.payload.view())) __builtin_trap();
    });
  }
  const mav::ParserStats& st = parser.stats();
  if (st.frames != frames || parser.pending() > 2 * mav::kMaxFrameBytes) __builtin_trap();
  return 0;
}

// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/mavlink_frame.hpp"

#include <algorithm>
#include <cstring>

#include "edgepose/codec/mavlink_crc.hpp"

namespace edgepose::codec::mavlink {

using core::Errc;
using core::fail;
using core::make_error;

std::size_t truncated_length(std::span<const std::uint8_t> payload) noexcept {
  std::size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) --n;
  return n;
}

core::Result<std::size_t> encode_frame(const FrameHeader& header, std::span<const std::uint8_t> payload,
                                       std::uint8_t crc_extra, std::span<std::uint8_t> out) noexcept {
  if (header.msgid > 0xFFFFFFU) return fail(make_error(Errc::invalid_argument, "mavlink", "msgid %u above 24 bits", header.msgid));
  if ((header.incompat_flags & kIncompatSigned) != 0) {
    return fail(make_error(Errc::invalid_argument, "mavlink", "signing is not supported"));
  }
  if (payload.size() > kMaxPayloadBytes) {
    return fail(make_error(Errc::invalid_argument, "mavlink", "payload of %zu bytes above %zu", payload.size(), kMaxPayloadBytes));
  }
  const std::size_t len = truncated_length(payload);
  const std::size_t size = kHeaderBytes + len + kChecksumBytes;
  if (out.size() < size) {
    return fail(make_error(Errc::invalid_argument, "mavlink", "output of %zu bytes, frame needs %zu", out.size(), size));
  }
  out[0] = kMagicV2;
  out[1] = static_cast<std::uint8_t>(len);
  out[2] = header.incompat_flags;
  out[3] = header.compat_flags;
  out[4] = header.seq;
  out[5] = header.sysid;
  out[6] = header.compid;
  out[7] = static_cast<std::uint8_t>(header.msgid);
  out[8] = static_cast<std::uint8_t>(header.msgid >> 8);
  out[9] = static_cast<std::uint8_t>(header.msgid >> 16);
  std::copy_n(payload.begin(), len, out.begin() + kHeaderBytes);
  std::uint16_t crc = crc_accumulate(kCrcSeed, out.subspan(1, kHeaderBytes - 1 + len));
  crc = crc_accumulate(crc, crc_extra);
  out[kHeaderBytes + len] = static_cast<std::uint8_t>(crc & 0xFF);
  out[kHeaderBytes + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  return size;
}

std::size_t Parser::write(std::span<const std::uint8_t> bytes) noexcept {
  if (begin_ > 0) {  // keep the held bytes at the front, so a whole frame always fits
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  const std::size_t n = std::min(bytes.size(), buffer_.size() - end_);
  std::copy_n(bytes.begin(), n, buffer_.begin() + static_cast<std::ptrdiff_t>(end_));
  end_ += n;
  return n;
}

const Frame* Parser::next() noexcept {
  for (;;) {
    while (begin_ < end_ && buffer_[begin_] != kMagicV2) {
      ++begin_;
      ++stats_.skipped_bytes;
    }
    const std::size_t available = end_ - begin_;
    if (available < kHeaderBytes) return nullptr;
    const std::uint8_t* b = buffer_.data() + begin_;
    const std::uint8_t len = b[1];
    const std::uint8_t incompat = b[2];
    if ((incompat & ~kIncompatSigned) != 0) {  // a flag we do not know changes the layout: drop
      ++stats_.bad_flags;
      ++begin_;
      continue;
    }
    const bool is_signed = (incompat & kIncompatSigned) != 0;
    const std::size_t size = kHeaderBytes + len + kChecksumBytes + (is_signed ? kSignatureBytes : 0);
    if (available < size) return nullptr;
    const std::uint32_t msgid = b[7] | (std::uint32_t{b[8]} << 8) | (std::uint32_t{b[9]} << 16);
    const MessageInfo* info = find_message(msgid);
    if (info == nullptr) {
      ++stats_.unknown_id;
      begin_ += size;
      continue;
    }
    std::uint16_t crc = crc_accumulate(kCrcSeed, std::span<const std::uint8_t>(b + 1, kHeaderBytes - 1 + len));
    crc = crc_accumulate(crc, info->crc_extra);
    const std::uint16_t received = static_cast<std::uint16_t>(b[kHeaderBytes + len] | (b[kHeaderBytes + len + 1] << 8));
    if (crc != received) {
      ++stats_.bad_crc;
      ++begin_;
      continue;
    }
    frame_.header = {incompat, b[3], b[4], b[5], b[6], msgid};
    frame_.payload.length = len;
    std::copy_n(b + kHeaderBytes, len, frame_.payload.bytes.begin());
    frame_.has_signature = is_signed;
    begin_ += size;
    ++stats_.frames;
    if (is_signed) ++stats_.signed_frames;
    return &frame_;
  }
}

}  // namespace edgepose::codec::mavlink

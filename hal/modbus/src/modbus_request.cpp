// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/modbus/modbus_request.hpp"

namespace edgepose::hal::modbus {

namespace {

std::uint16_t be16(std::span<const std::uint8_t> b, std::size_t at) noexcept {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}

Decision exception(Decision d, ExceptionCode code) noexcept {
  d.verdict = Verdict::exception;
  d.exception = code;
  return d;
}

Decision dropped(Decision d, DropReason why) noexcept {
  d.verdict = Verdict::drop;
  d.drop = why;
  return d;
}

bool in_bank(const BankLayout& layout, std::uint16_t address, std::uint16_t quantity) noexcept {
  return std::uint32_t{address} + quantity <= layout.register_count;
}

bool writable(const BankLayout& layout, std::uint16_t address, std::uint16_t quantity) noexcept {
  return layout.writable_count > 0 && address >= layout.writable_first &&
         std::uint32_t{address} + quantity <= std::uint32_t{layout.writable_first} + layout.writable_count;
}

}  // namespace

Decision validate_pdu(std::span<const std::uint8_t> pdu, const BankLayout& layout) noexcept {
  Decision d;
  d.pdu = pdu;
  if (pdu.empty()) return dropped(d, DropReason::truncated);
  d.function = pdu[0];
  Request& r = d.request;
  switch (pdu[0]) {
    case 0x03:
    case 0x04: {  // 6.3 / 6.4: fc, address, quantity
      if (pdu.size() != 5) return exception(d, ExceptionCode::illegal_data_value);
      r.function = static_cast<FunctionCode>(pdu[0]);
      r.read_address = be16(pdu, 1);
      r.read_quantity = be16(pdu, 3);
      if (r.read_quantity < 1 || r.read_quantity > kMaxReadQuantity) return exception(d, ExceptionCode::illegal_data_value);
      if (!in_bank(layout, r.read_address, r.read_quantity)) return exception(d, ExceptionCode::illegal_data_address);
      break;
    }
    case 0x06: {  // 6.6: fc, address, value (any value is legal)
      if (pdu.size() != 5) return exception(d, ExceptionCode::illegal_data_value);
      r.function = FunctionCode::write_single;
      r.write_address = be16(pdu, 1);
      r.write_quantity = 1;
      r.write_data = pdu.subspan(3, 2);
      if (!in_bank(layout, r.write_address, 1) || !writable(layout, r.write_address, 1)) {
        return exception(d, ExceptionCode::illegal_data_address);
      }
      break;
    }
    case 0x10: {  // 6.12: fc, address, quantity, byte count, values
      if (pdu.size() < 6) return exception(d, ExceptionCode::illegal_data_value);
      r.function = FunctionCode::write_multiple;
      r.write_address = be16(pdu, 1);
      r.write_quantity = be16(pdu, 3);
      const std::size_t byte_count = pdu[5];
      if (r.write_quantity < 1 || r.write_quantity > kMaxWriteQuantity || byte_count != 2U * r.write_quantity ||
          pdu.size() != 6 + byte_count) {
        return exception(d, ExceptionCode::illegal_data_value);
      }
      r.write_data = pdu.subspan(6, byte_count);
      if (!in_bank(layout, r.write_address, r.write_quantity) || !writable(layout, r.write_address, r.write_quantity)) {
        return exception(d, ExceptionCode::illegal_data_address);
      }
      break;
    }
    case 0x17: {  // 6.17: fc, read address, read qty, write address, write qty, byte count, values
      if (pdu.size() < 10) return exception(d, ExceptionCode::illegal_data_value);
      r.function = FunctionCode::read_write_multiple;
      r.read_address = be16(pdu, 1);
      r.read_quantity = be16(pdu, 3);
      r.write_address = be16(pdu, 5);
      r.write_quantity = be16(pdu, 7);
      const std::size_t byte_count = pdu[9];
      if (r.read_quantity < 1 || r.read_quantity > kMaxReadQuantity || r.write_quantity < 1 ||
          r.write_quantity > kMaxReadWriteWriteQuantity || byte_count != 2U * r.write_quantity ||
          pdu.size() != 10 + byte_count) {
        return exception(d, ExceptionCode::illegal_data_value);
      }
      r.write_data = pdu.subspan(10, byte_count);
      if (!in_bank(layout, r.read_address, r.read_quantity) || !in_bank(layout, r.write_address, r.write_quantity) ||
          !writable(layout, r.write_address, r.write_quantity)) {
        return exception(d, ExceptionCode::illegal_data_address);
      }
      break;
    }
    default:
      return exception(d, ExceptionCode::illegal_function);
  }
  d.verdict = Verdict::serve;
  return d;
}

Decision check_tcp_adu(std::span<const std::uint8_t> stream, const BankLayout& layout) noexcept {
  Decision d;
  if (stream.size() < 6) {
    d.verdict = Verdict::incomplete;
    return d;
  }
  d.transaction_id = be16(stream, 0);
  if (be16(stream, 2) != 0) return dropped(d, DropReason::bad_protocol_id);
  const std::size_t length = be16(stream, 4);  // unit id + PDU
  if (length < 2 || length > kMaxPduBytes + 1) return dropped(d, DropReason::bad_length);
  if (stream.size() < 6 + length) {
    d.verdict = Verdict::incomplete;
    return d;
  }
  const std::size_t frame_bytes = 6 + length;
  const std::uint8_t unit = stream[6];
  if (unit != layout.unit_id && !(layout.accept_unit_ff && unit == 0xFF)) {
    d.unit_id = unit;
    d.frame_bytes = frame_bytes;
    return dropped(d, DropReason::wrong_unit);
  }
  Decision v = validate_pdu(stream.subspan(7, length - 1), layout);
  v.transaction_id = d.transaction_id;
  v.unit_id = unit;
  v.frame_bytes = frame_bytes;
  return v;
}

Decision check_rtu_adu(std::span<const std::uint8_t> frame, const BankLayout& layout) noexcept {
  Decision d;
  d.frame_bytes = frame.size();
  if (frame.size() < 4 || frame.size() > kMaxRtuAduBytes) return dropped(d, DropReason::truncated);
  // Shorter than its function code needs (a gap cut it): truncated, whatever the last two bytes say.
  if (const std::size_t need = rtu_request_bytes(frame); need != 0 && frame.size() < need) {
    return dropped(d, DropReason::truncated);
  }
  const std::size_t body = frame.size() - 2;
  const std::uint16_t sent = static_cast<std::uint16_t>(frame[body] | (frame[body + 1] << 8));  // CRC low byte first
  if (crc16(frame.first(body)) != sent) return dropped(d, DropReason::bad_crc);
  d.unit_id = frame[0];
  if (frame[0] != layout.unit_id) return dropped(d, DropReason::wrong_unit);
  Decision v = validate_pdu(frame.subspan(1, body - 1), layout);
  v.unit_id = frame[0];
  v.frame_bytes = frame.size();
  return v;
}

std::size_t rtu_request_bytes(std::span<const std::uint8_t> frame) noexcept {
  if (frame.size() < 2) return 0;
  switch (frame[1]) {
    case 0x03:
    case 0x04:
    case 0x06: return 8;  // unit, fc, 2 x 16 bit, CRC
    case 0x10: return frame.size() < 7 ? 0 : 7 + std::size_t{frame[6]} + 2;
    case 0x17: return frame.size() < 11 ? 0 : 11 + std::size_t{frame[10]} + 2;
    default: return 0;
  }
}

std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept {
  std::uint16_t crc = 0xFFFF;
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1U) ? static_cast<std::uint16_t>((crc >> 1) ^ 0xA001) : static_cast<std::uint16_t>(crc >> 1);
  }
  return crc;
}

}  // namespace edgepose::hal::modbus

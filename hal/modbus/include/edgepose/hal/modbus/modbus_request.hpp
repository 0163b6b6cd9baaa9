// SPDX-License-Identifier: Apache-2.0
/// Modbus request validator: decides serve / exception / drop for one TCP or RTU ADU (pure, no I/O).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace edgepose::hal::modbus {

/// Function codes this server answers (Modbus Application Protocol V1.1b3, section 6).
enum class FunctionCode : std::uint8_t {
  read_holding = 0x03,         ///< 6.3
  read_input = 0x04,           ///< 6.4, served from the same bank as 0x03 (read-only view)
  write_single = 0x06,         ///< 6.6
  write_multiple = 0x10,       ///< 6.12
  read_write_multiple = 0x17,  ///< 6.17
};

/// Exception codes (section 7).
enum class ExceptionCode : std::uint8_t {
  none = 0,
  illegal_function = 0x01,
  illegal_data_address = 0x02,
  illegal_data_value = 0x03,
};

/// Spec limits (sections 6.3, 6.12, 6.17) and ADU sizes (MBAP 4.4.1, RTU serial line 2.5.1).
inline constexpr std::uint16_t kMaxReadQuantity = 125;
inline constexpr std::uint16_t kMaxWriteQuantity = 123;
inline constexpr std::uint16_t kMaxReadWriteWriteQuantity = 121;
inline constexpr std::size_t kMaxPduBytes = 253;
inline constexpr std::size_t kMbapHeaderBytes = 7;  ///< transaction, protocol, length, unit
inline constexpr std::size_t kMaxTcpAduBytes = kMbapHeaderBytes + kMaxPduBytes;  // 260
inline constexpr std::size_t kMaxRtuAduBytes = 256;  ///< unit + 253 PDU + 2 CRC

/// What the register bank looks like to a peer.
struct BankLayout {
  std::uint16_t register_count = 0;  ///< addresses [0, register_count) exist
  std::uint16_t writable_first = 0;  ///< peers may write [writable_first, writable_first + writable_count)
  std::uint16_t writable_count = 0;  ///< 0: the whole bank is read-only to peers
  std::uint8_t unit_id = 1;          ///< requests for another unit are dropped (no reply)
  /// TCP only: also serve unit id 0xFF, which the TCP implementation guide (4.4.1) recommends
  /// for a device addressed by its IP (libmodbus's default for TCP).
  bool accept_unit_ff = false;
};

enum class Verdict : std::uint8_t {
  serve,       ///< well-formed and allowed: answer it from the bank
  exception,   ///< answer with an exception response (`exception` holds the code)
  drop,        ///< answer nothing (`drop` says why)
  incomplete,  ///< TCP stream: more bytes are needed before a decision
};

enum class DropReason : std::uint8_t {
  none,
  bad_protocol_id,  ///< MBAP protocol identifier is not 0: the stream cannot be trusted, close it
  bad_length,       ///< MBAP length outside [2, 254]: no frame boundary, close it
  wrong_unit,       ///< unit id is not ours; the frame itself was well delimited
  bad_crc,          ///< RTU CRC-16 mismatch
  truncated,        ///< RTU frame shorter than unit + function + CRC, or than its function needs
};

/// A validated request; the fields that `function` does not use stay 0.
struct Request {
  FunctionCode function = FunctionCode::read_holding;
  std::uint16_t read_address = 0;
  std::uint16_t read_quantity = 0;
  std::uint16_t write_address = 0;
  std::uint16_t write_quantity = 0;
  std::span<const std::uint8_t> write_data;  ///< big-endian register values, 2 * write_quantity bytes
};

struct Decision {
  Verdict verdict = Verdict::drop;
  ExceptionCode exception = ExceptionCode::none;
  DropReason drop = DropReason::none;
  std::uint8_t function = 0;   ///< raw function code (echoed in an exception response)
  std::size_t frame_bytes = 0; ///< TCP: bytes of the stream this ADU used (consume them); RTU: frame size
  std::uint16_t transaction_id = 0;  ///< TCP only
  std::uint8_t unit_id = 0;
  std::span<const std::uint8_t> pdu;  ///< the request PDU (function code first)
  Request request;             ///< valid when verdict == serve
};

/// Checks one PDU (function code + data) against the layout. Order of checks follows the
/// spec's state diagrams (6.3, 6.12): function -> quantity/byte count (03) -> address (02).
/// A PDU whose size does not match its function is illegal data value (03).
Decision validate_pdu(std::span<const std::uint8_t> pdu, const BankLayout& layout) noexcept;

/// Frames and checks the ADU at the start of a TCP byte stream (MBAP 4.4.1: transaction id,
/// protocol id 0, length = unit + PDU bytes, unit id). Returns incomplete while the stream
/// holds less than one whole ADU; otherwise frame_bytes tells how many bytes to consume.
/// bad_protocol_id / bad_length mean the stream has lost framing: close the connection.
Decision check_tcp_adu(std::span<const std::uint8_t> stream, const BankLayout& layout) noexcept;

/// Checks one whole RTU frame (unit + PDU + CRC-16, low byte first; serial line spec 2.5.1.2).
Decision check_rtu_adu(std::span<const std::uint8_t> frame, const BankLayout& layout) noexcept;

/// RTU stream framing: how many bytes the request starting at frame[0] needs, from its
/// function code (unit + PDU + CRC), or 0 when it cannot tell yet (or never: unknown function,
/// then only the inter-frame gap ends the frame).
std::size_t rtu_request_bytes(std::span<const std::uint8_t> frame) noexcept;

/// CRC-16/MODBUS (polynomial 0xA001 reflected, init 0xFFFF; serial line spec 6.2.2).
std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace edgepose::hal::modbus

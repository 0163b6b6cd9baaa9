// SPDX-License-Identifier: Apache-2.0
// Request validator: every failure class of ROBOT_CELL.md "Known failure classes" as a hand-built
// ADU. Frames are written out byte by byte from the Modbus Application Protocol V1.1b3
// (sections 4.4.1 MBAP, 6.3/6.6/6.12/6.17 PDUs, 7 exceptions) and the serial line guide V1.02.
#include <gtest/gtest.h>

#include <vector>

#include "edgepose/hal/modbus/modbus_request.hpp"

namespace edgepose::hal::modbus {
namespace {

using Bytes = std::vector<std::uint8_t>;

// 100 registers; peers may write 10..19 (the command/handshake block).
constexpr BankLayout kLayout{100, 10, 10, 1};

Decision tcp(const Bytes& b) { return check_tcp_adu(b, kLayout); }
Decision rtu(const Bytes& b) { return check_rtu_adu(b, kLayout); }

// MBAP header for a PDU of pdu_bytes: transaction 0x0102, protocol 0, length, unit 1.
Bytes mbap(std::size_t pdu_bytes, std::uint8_t unit = 1) {
  return {0x01, 0x02, 0x00, 0x00, 0x00, static_cast<std::uint8_t>(pdu_bytes + 1), unit};
}
Bytes cat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
Bytes tcp_adu(const Bytes& pdu, std::uint8_t unit = 1) { return cat(mbap(pdu.size(), unit), pdu); }

TEST(ModbusCrc, MatchesTheCatalogueCheckValueAndTheSpecExample) {
  // CRC-16/MODBUS check value over "123456789" is 0x4B37 (Greg Cook's CRC catalogue).
  const Bytes digits{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16(digits), 0x4B37);
  // "01 03 00 00 00 0A C5 CD": read 10 holding registers from unit 1, as printed in many
  // vendor manuals and produced by mbpoll (CRC low byte first).
  EXPECT_EQ(crc16(Bytes{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A}), 0xCDC5);
}

TEST(ModbusValidator, ServesAWellFormedReadHolding) {
  const Decision d = tcp(tcp_adu({0x03, 0x00, 0x05, 0x00, 0x04}));
  ASSERT_EQ(d.verdict, Verdict::serve);
  EXPECT_EQ(d.frame_bytes, 12U);
  EXPECT_EQ(d.transaction_id, 0x0102);
  EXPECT_EQ(d.request.read_address, 5);
  EXPECT_EQ(d.request.read_quantity, 4);
}

TEST(ModbusValidator, ReadInputIsServedFromTheSameBank) {
  EXPECT_EQ(tcp(tcp_adu({0x04, 0x00, 0x00, 0x00, 0x01})).verdict, Verdict::serve);
}

TEST(ModbusValidator, ReadQuantityLimitsAreOneTo125) {
  EXPECT_EQ(tcp(tcp_adu({0x03, 0x00, 0x00, 0x00, 0x00})).exception, ExceptionCode::illegal_data_value);
  constexpr BankLayout big{1000, 0, 0, 1};
  EXPECT_EQ(check_tcp_adu(tcp_adu({0x03, 0x00, 0x00, 0x00, 125}), big).verdict, Verdict::serve);
  EXPECT_EQ(check_tcp_adu(tcp_adu({0x03, 0x00, 0x00, 0x00, 126}), big).exception, ExceptionCode::illegal_data_value);
}

TEST(ModbusValidator, AddressPlusQuantityPastTheBankIsIllegalAddress) {
  EXPECT_EQ(tcp(tcp_adu({0x03, 0x00, 99, 0x00, 0x01})).verdict, Verdict::serve);  // last register
  EXPECT_EQ(tcp(tcp_adu({0x03, 0x00, 99, 0x00, 0x02})).exception, ExceptionCode::illegal_data_address);
  // 0xFFFF + 125 would wrap a 16-bit sum back into the bank.
  EXPECT_EQ(tcp(tcp_adu({0x03, 0xFF, 0xFF, 0x00, 125})).exception, ExceptionCode::illegal_data_address);
}

TEST(ModbusValidator, UnknownFunctionIsIllegalFunction) {
  const Decision d = tcp(tcp_adu({0x2B, 0x0E, 0x01, 0x00}));  // read device id: not served
  EXPECT_EQ(d.verdict, Verdict::exception);
  EXPECT_EQ(d.exception, ExceptionCode::illegal_function);
  EXPECT_EQ(d.function, 0x2B);
  EXPECT_EQ(tcp(tcp_adu({0x01, 0x00, 0x00, 0x00, 0x08})).exception, ExceptionCode::illegal_function);  // coils
}

TEST(ModbusValidator, ABareFunctionCodeIsIllegalValueOrFunction) {
  EXPECT_EQ(tcp(tcp_adu({0x03})).exception, ExceptionCode::illegal_data_value);
  EXPECT_EQ(tcp(tcp_adu({0x10})).exception, ExceptionCode::illegal_data_value);
  EXPECT_EQ(tcp(tcp_adu({0x55})).exception, ExceptionCode::illegal_function);
}

TEST(ModbusValidator, WriteSingleOnlyInTheWritableRange) {
  EXPECT_EQ(tcp(tcp_adu({0x06, 0x00, 10, 0x12, 0x34})).verdict, Verdict::serve);
  EXPECT_EQ(tcp(tcp_adu({0x06, 0x00, 19, 0x12, 0x34})).verdict, Verdict::serve);
  EXPECT_EQ(tcp(tcp_adu({0x06, 0x00, 9, 0x12, 0x34})).exception, ExceptionCode::illegal_data_address);
  EXPECT_EQ(tcp(tcp_adu({0x06, 0x00, 20, 0x12, 0x34})).exception, ExceptionCode::illegal_data_address);
  EXPECT_EQ(tcp(tcp_adu({0x06, 0x00, 10, 0x12})).exception, ExceptionCode::illegal_data_value);  // short
}

TEST(ModbusValidator, WriteMultipleChecksQuantityByteCountAndRange) {
  const Bytes adu = tcp_adu({0x10, 0x00, 10, 0x00, 0x02, 0x04, 0xAA, 0xBB, 0xCC, 0xDD});
  const Decision ok = tcp(adu);  // write_data points into adu
  ASSERT_EQ(ok.verdict, Verdict::serve);
  ASSERT_EQ(ok.request.write_data.size(), 4U);
  EXPECT_EQ(ok.request.write_data[0], 0xAA);
  // byte count != 2 * quantity
  EXPECT_EQ(tcp(tcp_adu({0x10, 0x00, 10, 0x00, 0x02, 0x03, 0xAA, 0xBB, 0xCC})).exception, ExceptionCode::illegal_data_value);
  // byte count says 4, only 2 data bytes present
  EXPECT_EQ(tcp(tcp_adu({0x10, 0x00, 10, 0x00, 0x02, 0x04, 0xAA, 0xBB})).exception, ExceptionCode::illegal_data_value);
  // quantity 0 and 124 (limit 123)
  EXPECT_EQ(tcp(tcp_adu({0x10, 0x00, 10, 0x00, 0x00, 0x00})).exception, ExceptionCode::illegal_data_value);
  constexpr BankLayout all_writable{1000, 0, 1000, 1};
  EXPECT_EQ(check_tcp_adu(tcp_adu({0x10, 0x00, 0x00, 0x00, 124, 248, 0, 0}), all_writable).exception,
            ExceptionCode::illegal_data_value);
  // 124 registers with all their 248 bytes is a 254-byte PDU: longer than any ADU may be
  Bytes too_many{0x10, 0x00, 0x00, 0x00, 124, 248};
  too_many.resize(too_many.size() + 248, 0);
  EXPECT_EQ(check_tcp_adu(tcp_adu(too_many), all_writable).drop, DropReason::bad_length);
  Bytes max{0x10, 0x00, 0x00, 0x00, 123, 246};
  max.resize(max.size() + 246, 0);
  EXPECT_EQ(check_tcp_adu(tcp_adu(max), all_writable).verdict, Verdict::serve);
  // touching one read-only register (9..10, 19..20) refuses the whole write
  EXPECT_EQ(tcp(tcp_adu({0x10, 0x00, 9, 0x00, 0x02, 0x04, 0, 0, 0, 0})).exception, ExceptionCode::illegal_data_address);
  EXPECT_EQ(tcp(tcp_adu({0x10, 0x00, 19, 0x00, 0x02, 0x04, 0, 0, 0, 0})).exception, ExceptionCode::illegal_data_address);
}

TEST(ModbusValidator, ReadWriteMultipleChecksBothHalves) {
  // read 0..3, write 10..11
  const Bytes ok{0x17, 0x00, 0x00, 0x00, 0x04, 0x00, 10, 0x00, 0x02, 0x04, 1, 2, 3, 4};
  const Decision d = tcp(tcp_adu(ok));
  ASSERT_EQ(d.verdict, Verdict::serve);
  EXPECT_EQ(d.request.read_quantity, 4);
  EXPECT_EQ(d.request.write_address, 10);
  // writing a read-only register
  EXPECT_EQ(tcp(tcp_adu({0x17, 0x00, 0x00, 0x00, 0x04, 0x00, 0, 0x00, 0x02, 0x04, 1, 2, 3, 4})).exception,
            ExceptionCode::illegal_data_address);
  // read past the bank
  EXPECT_EQ(tcp(tcp_adu({0x17, 0x00, 98, 0x00, 0x04, 0x00, 10, 0x00, 0x02, 0x04, 1, 2, 3, 4})).exception,
            ExceptionCode::illegal_data_address);
  // byte count lies
  EXPECT_EQ(tcp(tcp_adu({0x17, 0x00, 0x00, 0x00, 0x04, 0x00, 10, 0x00, 0x02, 0x06, 1, 2, 3, 4})).exception,
            ExceptionCode::illegal_data_value);
}

TEST(ModbusValidator, WrongUnitIdIsDroppedButConsumed) {
  const Decision d = tcp(tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01}, 7));
  EXPECT_EQ(d.verdict, Verdict::drop);
  EXPECT_EQ(d.drop, DropReason::wrong_unit);
  EXPECT_EQ(d.frame_bytes, 12U);
}

TEST(ModbusValidator, Unit0xFFIsServedOnlyWhenTheLayoutSaysSo) {
  EXPECT_EQ(tcp(tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01}, 0xFF)).drop, DropReason::wrong_unit);
  BankLayout tcp_layout = kLayout;
  tcp_layout.accept_unit_ff = true;
  const Decision d = check_tcp_adu(tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01}, 0xFF), tcp_layout);
  EXPECT_EQ(d.verdict, Verdict::serve);
  EXPECT_EQ(d.unit_id, 0xFF);  // echoed in the response
  EXPECT_EQ(check_tcp_adu(tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01}, 0x02), tcp_layout).drop, DropReason::wrong_unit);
}

TEST(ModbusValidator, BadProtocolIdAndImpossibleLengthsLoseFraming) {
  Bytes bad_protocol = tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01});
  bad_protocol[3] = 0x01;
  EXPECT_EQ(tcp(bad_protocol).drop, DropReason::bad_protocol_id);
  Bytes length_one = tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01});
  length_one[5] = 1;  // unit id only, no function code
  EXPECT_EQ(tcp(length_one).drop, DropReason::bad_length);
  Bytes length_huge = tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01});
  length_huge[4] = 0x01;  // 256 + 6 > 254
  EXPECT_EQ(tcp(length_huge).drop, DropReason::bad_length);
}

TEST(ModbusValidator, LengthFieldLargerThanSentWaitsForMore) {
  Bytes adu = tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01});
  adu[5] = 12;  // claims 11 PDU bytes, 5 sent
  EXPECT_EQ(tcp(adu).verdict, Verdict::incomplete);
}

TEST(ModbusValidator, LengthFieldSmallerThanSentCutsThePdu) {
  Bytes adu = tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01});
  adu[5] = 4;  // PDU of 3 bytes: fc + address, no quantity
  const Decision d = tcp(adu);
  EXPECT_EQ(d.exception, ExceptionCode::illegal_data_value);
  EXPECT_EQ(d.frame_bytes, 10U);  // the two extra bytes are left as the start of the next ADU
}

TEST(ModbusValidator, SeveralRequestsInOneSegmentFrameOneByOne) {
  const Bytes first = tcp_adu({0x03, 0x00, 0x00, 0x00, 0x01});
  const Bytes second = tcp_adu({0x06, 0x00, 11, 0x00, 0x07});
  const Bytes third = tcp_adu({0x2B});
  const Bytes stream = cat(cat(first, second), third);
  std::span<const std::uint8_t> rest(stream);
  std::vector<Verdict> verdicts;
  while (!rest.empty()) {
    const Decision d = check_tcp_adu(rest, kLayout);
    ASSERT_NE(d.verdict, Verdict::incomplete);
    verdicts.push_back(d.verdict);
    rest = rest.subspan(d.frame_bytes);
  }
  EXPECT_EQ(verdicts, (std::vector<Verdict>{Verdict::serve, Verdict::serve, Verdict::exception}));
}

TEST(ModbusValidator, ARequestSplitAcrossSegmentsIsIncompleteUntilWhole) {
  const Bytes adu = tcp_adu({0x10, 0x00, 10, 0x00, 0x01, 0x02, 0xBE, 0xEF});
  for (std::size_t cut = 0; cut < adu.size(); ++cut) {
    EXPECT_EQ(check_tcp_adu({adu.data(), cut}, kLayout).verdict, Verdict::incomplete) << "cut at " << cut;
  }
  EXPECT_EQ(tcp(adu).verdict, Verdict::serve);
}

// RTU: unit + PDU + CRC (low byte first).
Bytes rtu_adu(Bytes body) {
  const std::uint16_t c = crc16(body);
  body.push_back(static_cast<std::uint8_t>(c & 0xFF));
  body.push_back(static_cast<std::uint8_t>(c >> 8));
  return body;
}

TEST(ModbusRtuValidator, ServesTheSpecExampleFrame) {
  // 01 03 00 00 00 01 84 0A: read one holding register at 0 from unit 1 (CRC from the
  // serial line guide's algorithm, as printed in vendor manuals).
  const Decision d = rtu({0x01, 0x03, 0x00, 0x00, 0x00, 0x01, 0x84, 0x0A});
  ASSERT_EQ(d.verdict, Verdict::serve);
  EXPECT_EQ(d.request.read_quantity, 1);
  EXPECT_EQ(rtu_adu({0x01, 0x03, 0x00, 0x00, 0x00, 0x01}), (Bytes{0x01, 0x03, 0x00, 0x00, 0x00, 0x01, 0x84, 0x0A}));
}

TEST(ModbusRtuValidator, BadCrcIsDropped) {
  EXPECT_EQ(rtu({0x01, 0x03, 0x00, 0x00, 0x00, 0x01, 0x84, 0x0B}).drop, DropReason::bad_crc);
  EXPECT_EQ(rtu({0x01, 0x03, 0x00, 0x00, 0x00, 0x02, 0x84, 0x0A}).drop, DropReason::bad_crc);  // payload changed
}

TEST(ModbusRtuValidator, TruncatedFramesAreDropped) {
  EXPECT_EQ(rtu({}).drop, DropReason::truncated);
  EXPECT_EQ(rtu({0x01, 0x03, 0x84}).drop, DropReason::truncated);
  // Shorter than its function needs (8 bytes for FC03), cut by an inter-frame gap: truncated,
  // even when the last two bytes happen to be a valid CRC.
  EXPECT_EQ(rtu({0x01, 0x03, 0x00, 0x00, 0x00}).drop, DropReason::truncated);
  EXPECT_EQ(rtu(rtu_adu({0x01, 0x03, 0x00, 0x00})).drop, DropReason::truncated);
  // Whole and CRC-correct but the byte count lies (2 for 2 registers): exception, not silence.
  EXPECT_EQ(rtu(rtu_adu({0x01, 0x10, 0x00, 10, 0x00, 0x02, 0x02, 0x00, 0x01})).exception,
            ExceptionCode::illegal_data_value);
}

TEST(ModbusRtuValidator, WrongUnitAndBroadcastAreDropped) {
  EXPECT_EQ(rtu(rtu_adu({0x02, 0x03, 0x00, 0x00, 0x00, 0x01})).drop, DropReason::wrong_unit);
  EXPECT_EQ(rtu(rtu_adu({0x00, 0x06, 0x00, 10, 0x00, 0x01})).drop, DropReason::wrong_unit);
}

TEST(ModbusRtuValidator, ExceptionsAsOverTcp) {
  EXPECT_EQ(rtu(rtu_adu({0x01, 0x06, 0x00, 0x00, 0x00, 0x01})).exception, ExceptionCode::illegal_data_address);
  EXPECT_EQ(rtu(rtu_adu({0x01, 0x41})).exception, ExceptionCode::illegal_function);
}

TEST(ModbusRtuFraming, ExpectedLengthFromTheFunctionCode) {
  EXPECT_EQ(rtu_request_bytes(Bytes{0x01}), 0U);
  EXPECT_EQ(rtu_request_bytes(Bytes{0x01, 0x03}), 8U);
  EXPECT_EQ(rtu_request_bytes(Bytes{0x01, 0x06}), 8U);
  EXPECT_EQ(rtu_request_bytes(Bytes{0x01, 0x10, 0, 0, 0, 2}), 0U);  // byte count not there yet
  EXPECT_EQ(rtu_request_bytes(Bytes{0x01, 0x10, 0, 0, 0, 2, 4}), 13U);
  EXPECT_EQ(rtu_request_bytes(Bytes{0x01, 0x17, 0, 0, 0, 1, 0, 10, 0, 1, 2}), 15U);
  EXPECT_EQ(rtu_request_bytes(Bytes{0x01, 0x2B, 0x0E}), 0U);  // unknown: only the gap ends it
}

}  // namespace
}  // namespace edgepose::hal::modbus

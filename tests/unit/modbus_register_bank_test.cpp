// SPDX-License-Identifier: Apache-2.0
// RegisterBank: response PDUs written out by hand from sections 6.3, 6.6, 6.12 and 6.17, and
// the estimator's and the peer's views of the same registers.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>
#include <vector>

#include "edgepose/hal/modbus/register_bank.hpp"

namespace edgepose::hal::modbus {
namespace {

using Bytes = std::vector<std::uint8_t>;
constexpr BankLayout kLayout{32, 4, 4, 1};

Bytes serve(RegisterBank& bank, const Bytes& pdu) {
  const Decision d = validate_pdu(pdu, bank.layout());
  EXPECT_EQ(d.verdict, Verdict::serve);
  std::array<std::uint8_t, kMaxPduBytes> out{};
  return Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(bank.serve(d.request, out)));
}

TEST(ModbusRegisterBank, ConfigureRefusesAnEmptyBankAndAWritableRangeOutside) {
  RegisterBank bank;
  EXPECT_EQ(bank.configure({0, 0, 0, 1}, "t").error().code, core::Errc::invalid_config);
  EXPECT_EQ(bank.configure({10, 8, 3, 1}, "t").error().code, core::Errc::invalid_config);
  EXPECT_TRUE(bank.configure({10, 8, 2, 1}, "t"));
}

TEST(ModbusRegisterBank, ReadHoldingAnswersByteCountAndBigEndianValues) {
  RegisterBank bank;
  ASSERT_TRUE(bank.configure(kLayout, "t"));
  const std::array<std::uint16_t, 2> v{0x1234, 0xABCD};
  ASSERT_TRUE(bank.write(2, v, "t"));
  EXPECT_EQ(serve(bank, {0x03, 0x00, 0x02, 0x00, 0x02}), (Bytes{0x03, 0x04, 0x12, 0x34, 0xAB, 0xCD}));
  EXPECT_EQ(serve(bank, {0x04, 0x00, 0x03, 0x00, 0x01}), (Bytes{0x04, 0x02, 0xAB, 0xCD}));
}

TEST(ModbusRegisterBank, PeerWritesLandAndEchoAsTheSpecSays) {
  RegisterBank bank;
  ASSERT_TRUE(bank.configure(kLayout, "t"));
  EXPECT_EQ(serve(bank, {0x06, 0x00, 0x04, 0xBE, 0xEF}), (Bytes{0x06, 0x00, 0x04, 0xBE, 0xEF}));
  EXPECT_EQ(serve(bank, {0x10, 0x00, 0x05, 0x00, 0x02, 0x04, 0x00, 0x01, 0x00, 0x02}),
            (Bytes{0x10, 0x00, 0x05, 0x00, 0x02}));
  std::array<std::uint16_t, 3> seen{};
  ASSERT_TRUE(bank.read(4, seen, "t"));
  EXPECT_EQ(seen, (std::array<std::uint16_t, 3>{0xBEEF, 1, 2}));
}

TEST(ModbusRegisterBank, ReadWriteMultipleWritesBeforeReading) {
  RegisterBank bank;
  ASSERT_TRUE(bank.configure(kLayout, "t"));
  // write 0x0102 to 4, read 3..4: the read sees the new value (6.17: write first)
  EXPECT_EQ(serve(bank, {0x17, 0x00, 0x03, 0x00, 0x02, 0x00, 0x04, 0x00, 0x01, 0x02, 0x01, 0x02}),
            (Bytes{0x17, 0x04, 0x00, 0x00, 0x01, 0x02}));
}

TEST(ModbusRegisterBank, EstimatorRangesOutsideAreInvalidArgument) {
  RegisterBank bank;
  ASSERT_TRUE(bank.configure(kLayout, "t"));
  std::array<std::uint16_t, 2> v{};
  EXPECT_EQ(bank.write(31, v, "t").error().code, core::Errc::invalid_argument);
  EXPECT_EQ(bank.read(65535, v, "t").error().code, core::Errc::invalid_argument);
  EXPECT_EQ(bank.read(0, std::span<std::uint16_t>{}, "t").error().code, core::Errc::invalid_argument);
  EXPECT_TRUE(bank.write(30, v, "t"));  // the estimator may write read-only (to peers) registers
}

TEST(ModbusRegisterBank, ExceptionPdu) {
  std::array<std::uint8_t, 2> out{};
  EXPECT_EQ(exception_pdu(0x10, ExceptionCode::illegal_data_address, out), 2U);
  EXPECT_EQ(out, (std::array<std::uint8_t, 2>{0x90, 0x02}));
}

TEST(ModbusRegisterBank, APeerNeverSeesHalfAWrite) {
  // The writer fills 0..23 with one value per call; a reader serving FC03 must always see
  // 24 equal registers.
  RegisterBank bank;
  ASSERT_TRUE(bank.configure(kLayout, "t"));
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    std::array<std::uint16_t, 24> v{};
    for (std::uint16_t i = 0; !stop; ++i) {
      v.fill(i);
      (void)bank.write(0, v, "t");
    }
  });
  const Bytes pdu{0x03, 0x00, 0x00, 0x00, 24};
  const Decision d = validate_pdu(pdu, bank.layout());
  std::array<std::uint8_t, kMaxPduBytes> out{};
  int torn = 0;
  for (int n = 0; n < 20000; ++n) {
    ASSERT_EQ(bank.serve(d.request, out), 50U);
    for (std::size_t i = 1; i < 24; ++i) {
      if (out[2 + 2 * i] != out[2] || out[3 + 2 * i] != out[3]) ++torn;
    }
  }
  stop = true;
  writer.join();
  EXPECT_EQ(torn, 0);
}

}  // namespace
}  // namespace edgepose::hal::modbus

// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for the Modbus request validator and the answers built from it: the input
// is a TCP byte stream (framed ADU by ADU, as ModbusTcpServer does) and, whole, an RTU frame.
// Served requests are executed on a small bank; ASan/UBSan catch any out-of-bounds access,
// and the checks below abort on a broken invariant.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "edgepose/hal/modbus/modbus_request.hpp"
#include "edgepose/hal/modbus/register_bank.hpp"

namespace {

using namespace edgepose::hal::modbus;

void check(bool ok) {
  if (!ok) std::abort();
}

RegisterBank& bank() {
  static RegisterBank b;
  static const bool configured = static_cast<bool>(b.configure({200, 50, 20, 1, true}, "fuzz"));
  check(configured);
  return b;
}

void answer(const Decision& d) {
  std::array<std::uint8_t, kMaxPduBytes> out{};
  if (d.verdict == Verdict::serve) {
    const std::size_t n = bank().serve(d.request, out);
    check(n >= 2 && n <= kMaxPduBytes);
    check(out[0] == d.function);
  } else if (d.verdict == Verdict::exception) {
    check(d.exception != ExceptionCode::none);
    check(exception_pdu(d.function, d.exception, out) == 2);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  // TCP: consume ADUs until the stream is incomplete or its framing is lost.
  std::span<const std::uint8_t> rest = input;
  while (!rest.empty()) {
    const Decision d = check_tcp_adu(rest, bank().layout());
    if (d.verdict == Verdict::incomplete) break;
    if (d.verdict == Verdict::drop && (d.drop == DropReason::bad_protocol_id || d.drop == DropReason::bad_length)) break;
    check(d.frame_bytes >= 8 && d.frame_bytes <= kMaxTcpAduBytes && d.frame_bytes <= rest.size());
    answer(d);
    rest = rest.subspan(d.frame_bytes);
  }
  // RTU: the whole input as one gap-delimited frame, and the length the framer would expect.
  const Decision r = check_rtu_adu(input, bank().layout());
  check(r.verdict != Verdict::incomplete);
  answer(r);
  const std::size_t need = rtu_request_bytes(input);
  check(need == 0 || (need >= 8 && need <= 11 + 255 + 2));
  return 0;
}

// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: PcapReader on arbitrary file contents (written to a memory-backed file), read
// to the end with and without a port filter.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "edgepose/hal/lidar/pcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("pcap_fuzz", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) return 0;
  edgepose::hal::lidar::PcapReader reader;
  if (!reader.open(path)) return 0;
  for (const std::uint16_t port : {std::uint16_t{0}, std::uint16_t{2368}}) {
    for (int i = 0; i < 10000; ++i) {
      auto d = reader.next(port);
      if (!d) break;
      if (d->payload.size() > edgepose::hal::lidar::PcapReader::kMaxRecordBytes) __builtin_trap();
    }
    if (!reader.rewind()) __builtin_trap();
  }
  return 0;
}

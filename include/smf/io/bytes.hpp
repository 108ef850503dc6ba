#pragma once
// Byte-level helpers the binary formats share (checkpoints, NPY, PNG, .glb, frame files):
//   host_little_endian()      whether the host stores integers little-endian
//   crc32(p, n [, crc])       the standard CRC-32 (zlib, PNG), chainable: crc32(b, m, crc32(a, n))
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace smf {

inline bool host_little_endian() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

inline uint32_t crc32(const unsigned char* p, std::size_t n, uint32_t crc = 0) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

}  // namespace smf

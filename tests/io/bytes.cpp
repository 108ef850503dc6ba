#include "smf/io/bytes.hpp"

#include <doctest/doctest.h>

#include <string>

TEST_CASE("crc32 is the standard CRC-32 (the check value of '123456789') and chains") {
  const std::string s = "123456789";
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  CHECK(smf::crc32(p, s.size()) == 0xCBF43926u);
  CHECK(smf::crc32(p + 4, 5, smf::crc32(p, 4)) == 0xCBF43926u);
  CHECK(smf::crc32(p, 0) == 0u);
}

TEST_CASE("host_little_endian matches the byte order of a stored integer") {
  const uint32_t v = 0x01020304u;
  unsigned char b[4];
  std::memcpy(b, &v, 4);
  CHECK(smf::host_little_endian() == (b[0] == 0x04));
}

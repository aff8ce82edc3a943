// Byte-order helpers for the binary readers and writers (PLY, STL). Loads
// and stores go through memcpy, so unaligned data is fine.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

namespace crustfill::io {

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

template <typename T>
T byteSwapped(T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (size_t i = 0; i < sizeof(T) / 2; ++i) {
    uint8_t t = b[i];
    b[i] = b[sizeof(T) - 1 - i];
    b[sizeof(T) - 1 - i] = t;
  }
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// Loads a T stored in little (bigEndian = false) or big endian order.
template <typename T>
T load(const uint8_t* p, bool bigEndian) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return bigEndian == kHostLittleEndian ? byteSwapped(v) : v;
}

// Appends v in little endian order.
template <typename T>
void storeLittle(std::vector<uint8_t>& out, T v) {
  if (!kHostLittleEndian) v = byteSwapped(v);
  size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}

}  // namespace crustfill::io

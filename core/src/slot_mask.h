// Equality masks over a row of eight 32-bit slots, for the reconstruction's
// fixed-width per-vertex rows (the front's VertexEdges, the extraction's
// padded fans and gap-closing pairs): one bit mask instead of a scan whose
// exit would be a branch mispredicted where a row ends.
#pragma once

#include <cstdint>
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
#include <emmintrin.h>
#endif

namespace crustfill {

// Bit r set when t[r] == x, r < 8. kAligned: t is 16-byte aligned (lets the
// compares take their operand from memory). With SSE2 two compares of four
// slots and their sign masks; the scan in order otherwise (wasm).
template <bool kAligned = false>
inline uint32_t slotsEqual8(const uint32_t* t, uint32_t x) {
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
  auto load = [](const uint32_t* p) {
    const __m128i* q = reinterpret_cast<const __m128i*>(p);
    return kAligned ? _mm_load_si128(q) : _mm_loadu_si128(q);
  };
  const __m128i xx = _mm_set1_epi32(int(x));
  const __m128i lo = _mm_cmpeq_epi32(load(t), xx);
  const __m128i hi = _mm_cmpeq_epi32(load(t + 4), xx);
  return uint32_t(_mm_movemask_ps(_mm_castsi128_ps(lo))) |
         uint32_t(_mm_movemask_ps(_mm_castsi128_ps(hi))) << 4;
#else
  uint32_t m = 0;
  for (uint32_t r = 0; r < 8; ++r) m |= uint32_t(t[r] == x) << r;
  return m;
#endif
}

// The bits set in each of the two low bytes of m (m < 2^16): byte 0's count
// in bits 0-7 of the result, byte 1's in bits 8-15. Without -mpopcnt (the
// native build targets baseline x86-64) g++ compiles __builtin_popcount to a
// call of libgcc's __popcountdi2: 1.4 M of blobby.xyz's instructions in the
// extraction's scans, calls included. Here three steps of the bit-parallel
// sum; one popcount per byte where the instruction exists (wasm's i32.popcnt).
inline uint32_t byteBitCounts16(uint32_t m) {
#if defined(__POPCNT__) || defined(__EMSCRIPTEN__)
  return uint32_t(__builtin_popcount(m & 0xFFu)) | uint32_t(__builtin_popcount(m >> 8)) << 8;
#else
  m = m - ((m >> 1) & 0x5555u);
  m = (m & 0x3333u) + ((m >> 2) & 0x3333u);
  return (m + (m >> 4)) & 0x0F0Fu;
#endif
}
// The bits set in m < 2^16.
inline uint32_t bitCount16(uint32_t m) {
#if defined(__POPCNT__) || defined(__EMSCRIPTEN__)
  return uint32_t(__builtin_popcount(m));
#else
  const uint32_t c = byteBitCounts16(m);
  return (c & 0xFFu) + (c >> 8);
#endif
}

}  // namespace crustfill

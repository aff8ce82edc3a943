// Number parsing for the ascii readers.
//
// Fast path (Clinger 1990, "How to read floating point numbers accurately"):
// a decimal with at most 19 significant digits whose integer significand m is
// at most 2^53 and whose decimal exponent e has |e| <= 22 is exactly m * 10^e
// or m / 10^-e, where both operands are exact doubles, so one IEEE operation
// rounds it correctly. Everything else (long significands such as the 17
// digits of "%.17g", large exponents) goes to std::from_chars where the
// standard library has it for double, else to strtod on a NUL-terminated copy
// of the already validated token; all of these round correctly.
// strtod is only ever given tokens that match the grammar of io_text.h, so
// the locale's decimal point cannot matter for programs that keep the "C"
// locale (the CLI and the wasm module do).
#include "io_text.h"

#if __has_include(<version>)
#include <version>  // __cpp_lib_to_chars
#endif
// libstdc++ 11+ has a correctly rounded floating-point from_chars (fast_float);
// Emscripten 3.1.6's libc++ has none, and uses strtod alone.
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
#include <charconv>
#include <system_error>
#define CRUSTFILL_HAVE_DOUBLE_FROM_CHARS 1
#endif

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace crustfill::io {
namespace {

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

char lower(char c) {
  return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c;
}

bool equalsLower(std::string_view s, const char* word) {
  size_t n = std::strlen(word);
  if (s.size() != n) return false;
  for (size_t i = 0; i < n; ++i)
    if (lower(s[i]) != word[i]) return false;
  return true;
}

// Moves p past an optional sign; true when it was '-'.
bool takeSign(const char*& p, const char* end) {
  if (p != end && (*p == '+' || *p == '-')) return *p++ == '-';
  return false;
}

double slowParse(std::string_view token) {
#ifdef CRUSTFILL_HAVE_DOUBLE_FROM_CHARS
  // from_chars takes no '+' sign; the token's grammar is already checked.
  const char* p = token.data();
  const char* end = p + token.size();
  const bool negative = takeSign(p, end);
  double v;
  const std::from_chars_result r = std::from_chars(p, end, v, std::chars_format::general);
  if (r.ec == std::errc() && r.ptr == end) return negative ? -v : v;
    // Out of range: strtod below gives the infinity or the subnormal.
#endif
  char local[64];
  std::string heap;
  const char* text;
  if (token.size() < sizeof(local)) {
    std::memcpy(local, token.data(), token.size());
    local[token.size()] = '\0';
    text = local;
  } else {
    heap.assign(token.data(), token.size());
    text = heap.c_str();
  }
  // Overflow gives +-HUGE_VAL (infinity) and underflow a correctly rounded
  // subnormal or zero; errno is not needed for either.
  return std::strtod(text, nullptr);
}

}  // namespace

bool parseDouble(std::string_view token, double& out) {
  const char* p = token.data();
  const char* end = p + token.size();
  const bool negative = takeSign(p, end);
  if (p == end) return false;
  if (!isDigit(*p) && *p != '.') {
    std::string_view word(p, size_t(end - p));
    if (equalsLower(word, "nan")) {
      out = negative ? -__builtin_nan("") : __builtin_nan("");
      return true;
    }
    if (equalsLower(word, "inf") || equalsLower(word, "infinity")) {
      out = negative ? -__builtin_inf() : __builtin_inf();
      return true;
    }
    return false;
  }

  // Validate the grammar while accumulating the significand.
  uint64_t mantissa = 0;
  int significantDigits = 0;  // digits accumulated in `mantissa` after leading zeros
  int droppedDigits = 0;      // integer-part digits beyond 19 (scale by 10 each)
  int fractionDigits = 0;     // fraction digits accumulated in `mantissa`
  bool inexact = false;       // a nonzero digit did not fit in `mantissa`
  size_t digits = 0;
  for (; p != end && isDigit(*p); ++p, ++digits) {
    if (significantDigits < 19) {
      mantissa = mantissa * 10 + uint64_t(*p - '0');
      if (mantissa != 0) ++significantDigits;
    } else {
      ++droppedDigits;
      inexact |= *p != '0';
    }
  }
  if (p != end && *p == '.') {
    ++p;
    for (; p != end && isDigit(*p); ++p, ++digits) {
      if (significantDigits < 19) {
        mantissa = mantissa * 10 + uint64_t(*p - '0');
        if (mantissa != 0) ++significantDigits;
        ++fractionDigits;
      } else {
        inexact |= *p != '0';
      }
    }
  }
  if (digits == 0) return false;
  int exponent = 0;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool negativeExponent = false;
    if (p != end && (*p == '+' || *p == '-')) {
      negativeExponent = *p == '-';
      ++p;
    }
    if (p == end || !isDigit(*p)) return false;
    for (; p != end && isDigit(*p); ++p)
      if (exponent < 100000) exponent = exponent * 10 + (*p - '0');
    if (negativeExponent) exponent = -exponent;
  }
  if (p != end) return false;

  if (mantissa == 0 && !inexact) {
    out = negative ? -0.0 : 0.0;
    return true;
  }
  const int e10 = exponent + droppedDigits - fractionDigits;
  if (!inexact && mantissa <= (uint64_t(1) << 53) && e10 >= -22 && e10 <= 22) {
    double m = double(mantissa);
    double v = e10 >= 0 ? m * kPow10[e10] : m / kPow10[-e10];
    out = negative ? -v : v;
    return true;
  }
  out = slowParse(token);
  return true;
}

bool parseInt64(std::string_view token, int64_t& out) {
  const char* p = token.data();
  const char* end = p + token.size();
  const bool negative = takeSign(p, end);
  if (p == end) return false;
  uint64_t v = 0;
  const uint64_t limit = negative ? uint64_t(INT64_MAX) + 1 : uint64_t(INT64_MAX);
  for (; p != end; ++p) {
    if (!isDigit(*p)) return false;
    uint64_t d = uint64_t(*p - '0');
    if (v > (limit - d) / 10) return false;
    v = v * 10 + d;
  }
  out = negative ? int64_t(0 - v) : int64_t(v);
  return true;
}

std::string quoteToken(std::string_view token) {
  std::string s = "'";
  size_t n = 0;
  for (char c : token) {
    if (++n > 32) {
      s += "...";
      break;
    }
    unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      s += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02X", u);
      s += buf;
    }
  }
  s += "'";
  return s;
}

}  // namespace crustfill::io

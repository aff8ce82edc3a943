// Text scanning shared by the ascii readers (xyz, ascii PLY, OBJ, OFF, ascii
// STL): a cursor over [begin, end) that tracks the 1-based line number for
// messages, splits lines into tokens, and parses numbers without reading past
// the end of the buffer (the buffer is not NUL-terminated).
//
// Number grammar (the same for every format, locale independent):
//   [+-]? (digits ['.' digits*] | '.' digits) ([eE] [+-]? digits)?
//   or, case-insensitively, [+-]? (nan | inf | infinity).
// Hexadecimal floats, digit separators and "1.#INF"-style spellings are not
// numbers. Values are correctly rounded (round to nearest even).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace crustfill::io {

// Parses the whole of `token` as a number; false when it is not one. A value
// that overflows becomes +-infinity (and is then counted as non-finite).
bool parseDouble(std::string_view token, double& out);

// Parses the whole of `token` as a decimal integer ([+-]? digits) that fits
// in int64; false otherwise.
bool parseInt64(std::string_view token, int64_t& out);

// `token` quoted for an error message: at most 32 characters, non-printable
// bytes escaped as \xHH.
std::string quoteToken(std::string_view token);

class TextCursor {
 public:
  // `commas` makes ',' and ';' separate tokens like blanks (xyz/csv files).
  // `slashComments` makes "//" start a comment like '#'.
  TextCursor(const uint8_t* begin, const uint8_t* end, bool commas = false,
             bool slashComments = false)
      : p_(begin), end_(end), commas_(commas), slashComments_(slashComments) {}

  size_t line() const { return line_; }
  bool atEnd() const { return p_ >= end_; }
  const uint8_t* position() const { return p_; }

  // Next token of the current line; empty when the line (or the data) has
  // no more tokens. A comment ends the line.
  std::string_view token() {
    skipBlanks();
    if (p_ >= end_ || isLineEnd(*p_) || startsComment()) return {};
    const uint8_t* start = p_;
    while (p_ < end_ && !isBlank(*p_) && !isLineEnd(*p_) && !startsComment()) ++p_;
    return {reinterpret_cast<const char*>(start), size_t(p_ - start)};
  }

  // True when the current line has no more tokens.
  bool atLineEnd() {
    skipBlanks();
    return p_ >= end_ || isLineEnd(*p_) || startsComment();
  }

  // Moves to the start of the next line ("\n", "\r\n" and a lone "\r" all
  // end a line). Returns false at the end of the data.
  bool nextLine() {
    while (p_ < end_ && !isLineEnd(*p_)) ++p_;
    if (p_ >= end_) return false;
    if (*p_ == '\r' && p_ + 1 < end_ && p_[1] == '\n') ++p_;
    ++p_;
    ++line_;
    return true;
  }

  // The next token, moving over line ends, blank lines and comments as
  // needed; empty only at the end of the data.
  std::string_view anyToken() {
    for (;;) {
      std::string_view t = token();
      if (!t.empty()) return t;
      if (!nextLine()) return {};
    }
  }

  // Moves to the first line that has a token (or to the end of the data).
  void skipEmptyLines() {
    while (atLineEnd() && nextLine()) {
    }
  }

 private:
  bool isBlank(uint8_t c) const {
    return c == ' ' || c == '\t' || c == '\f' || c == '\v' || (commas_ && (c == ',' || c == ';'));
  }
  static bool isLineEnd(uint8_t c) { return c == '\n' || c == '\r'; }
  bool startsComment() const {
    return *p_ == '#' || (slashComments_ && *p_ == '/' && p_ + 1 < end_ && p_[1] == '/');
  }
  void skipBlanks() {
    while (p_ < end_ && isBlank(*p_)) ++p_;
  }

  const uint8_t* p_;
  const uint8_t* end_;
  size_t line_ = 1;
  bool commas_;
  bool slashComments_;
};

}  // namespace crustfill::io

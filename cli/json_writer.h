// A small streaming JSON writer for the CLI's --stats and inspect output.
// Commas and nesting are tracked by the writer; strings are escaped per
// RFC 8259 (quote, backslash, control characters; other bytes pass through,
// so UTF-8 file names stay readable). Non-finite numbers become null.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace crustfill::cli {

class JsonWriter {
 public:
  JsonWriter& beginObject() { return open('{'); }
  JsonWriter& endObject() { return close('}'); }
  JsonWriter& beginArray() { return open('['); }
  JsonWriter& endArray() { return close(']'); }
  // Inside an object: the key of the next value.
  JsonWriter& key(const std::string& k);
  JsonWriter& value(const std::string& s);
  JsonWriter& value(const char* s) { return value(std::string(s)); }
  JsonWriter& value(bool b);
  JsonWriter& value(double d);
  JsonWriter& value(uint64_t n);
  JsonWriter& value(int64_t n);
  JsonWriter& value(uint32_t n) { return value(uint64_t(n)); }
  JsonWriter& value(int n) { return value(int64_t(n)); }
  JsonWriter& null();
  // key(k).value(v)
  template <typename T>
  JsonWriter& field(const std::string& k, const T& v) {
    return key(k).value(v);
  }
  const std::string& str() const { return out_; }

 private:
  JsonWriter& open(char c);
  JsonWriter& close(char c);
  void separate();
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool afterKey_ = false;
};

std::string jsonEscape(const std::string& s);

}  // namespace crustfill::cli

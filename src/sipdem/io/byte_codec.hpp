#pragma once
// Little-endian encoding of plain values for binary files (checkpoints): every field is
// written explicitly, so the file layout does not depend on struct padding, and every
// read is bounds-checked, so a short or corrupt file is an error, never a crash.
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sipdem {

// A binary input that cannot be decoded (truncated, corrupt, of another version...).
struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  void u8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(uint32_t v) { put(v, 4); }
  void u64(uint64_t v) { put(v, 8); }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void i64(int64_t v) { u64(static_cast<uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void text(const std::string& s) {
    u64(s.size());
    out_.append(s);
  }
  void raw(std::string_view s) { out_.append(s); }
  template <class T, class F>
  void vec(const std::vector<T>& v, F&& each) {
    u64(v.size());
    for (const T& x : v) each(x);
  }
  void f64s(const std::vector<double>& v) { vec(v, [&](double x) { f64(x); }); }
  void i32s(const std::vector<int32_t>& v) { vec(v, [&](int32_t x) { i32(x); }); }

  const std::string& bytes() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  void put(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  std::string out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  uint8_t u8() { return static_cast<uint8_t>(get(1)); }
  uint32_t u32() { return static_cast<uint32_t>(get(4)); }
  uint64_t u64() { return get(8); }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  int64_t i64() { return static_cast<int64_t>(u64()); }
  double f64() { return std::bit_cast<double>(u64()); }
  bool boolean() {
    const uint8_t v = u8();
    if (v > 1) throw DecodeError("a flag holds a value other than 0 or 1");
    return v == 1;
  }
  std::string text() {
    const size_t n = count(1);
    std::string s(in_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  std::string_view raw(size_t n) {
    need(n);
    const std::string_view s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  // Reads a length and then that many elements of at least `min_bytes` each; the length
  // is checked against what is left before anything is allocated.
  template <class T, class F>
  std::vector<T> vec(size_t min_bytes, F&& each) {
    const size_t n = count(min_bytes);
    std::vector<T> v;
    v.reserve(n);
    for (size_t i = 0; i < n; ++i) v.push_back(each());
    return v;
  }
  std::vector<double> f64s() { return vec<double>(8, [&] { return f64(); }); }
  std::vector<int32_t> i32s() { return vec<int32_t>(4, [&] { return i32(); }); }

  size_t left() const { return in_.size() - pos_; }

 private:
  void need(size_t n) const {
    if (n > left()) throw DecodeError("the data ends early (truncated)");
  }
  size_t count(size_t min_bytes) {
    const uint64_t n = u64();
    if (n > left() / min_bytes) throw DecodeError("a length field exceeds the data left (corrupt or truncated)");
    return static_cast<size_t>(n);
  }
  uint64_t get(int n) {
    need(static_cast<size_t>(n));
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(in_[pos_ + i])) << (8 * i);
    pos_ += static_cast<size_t>(n);
    return v;
  }
  std::string_view in_;
  size_t pos_ = 0;
};

// CRC-32 (IEEE 802.3, the zlib polynomial) of the bytes.
uint32_t crc32(std::string_view bytes);

// FNV-1a, 64 bit: a fingerprint of the bytes.
uint64_t fnv1a64(std::string_view bytes);

}  // namespace sipdem

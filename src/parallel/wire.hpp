// The bytes of the messages between the ranks of an MPI sweep: unsigned
// integers little-endian by byte, text as its length and its bytes. Both ends
// run the same program, so nothing here is versioned.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace frictionlab::parallel {

class Writer {
 public:
  Writer& u8(std::uint8_t value) {
    bytes_.push_back(static_cast<char>(value));
    return *this;
  }
  Writer& u64(std::uint64_t value) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
    return *this;
  }
  Writer& text(const std::string& value) {
    u64(value.size());
    bytes_ += value;
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(bytes_[at_++]);
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t value = 0;
    for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[at_++])) << (8 * i);
    return value;
  }
  std::string text() {
    const std::uint64_t size = u64();
    need(size);
    std::string value = bytes_.substr(at_, size);
    at_ += size;
    return value;
  }

 private:
  void need(std::uint64_t size) const {
    if (size > bytes_.size() - at_) throw std::runtime_error("MPI sweep: a message between ranks is cut short");
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

}  // namespace frictionlab::parallel

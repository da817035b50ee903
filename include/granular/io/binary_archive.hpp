#pragma once
// A minimal binary archive for checkpoints: trivially copyable values and vectors of them,
// each vector prefixed with its length. Native endianness: a checkpoint is read back by the
// same build on the same kind of machine (that is what bit-identical resume promises).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace granular {

/// Types stored as raw bytes: trivially copyable ones, and plain fixed-size aggregates such as
/// Eigen's fixed-size vectors (standard layout, no resources to release).
template <class T>
concept bitwise_storable =
    std::is_trivially_copyable_v<T> || (std::is_standard_layout_v<T> && std::is_trivially_destructible_v<T>);

struct checkpoint_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class binary_writer {
public:
  template <bitwise_storable T>
  void put(const T& v) {
    const auto* b = reinterpret_cast<const unsigned char*>(&v);
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
  }
  template <bitwise_storable T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if constexpr (std::is_empty_v<T>) return;
    else {
      const auto* b = reinterpret_cast<const unsigned char*>(v.data());
      bytes_.insert(bytes_.end(), b, b + v.size() * sizeof(T));
    }
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

private:
  std::vector<unsigned char> bytes_;
};

class binary_reader {
public:
  explicit binary_reader(std::vector<unsigned char> b) : bytes_(std::move(b)) {}
  template <bitwise_storable T>
  void get(T& v) {
    need(sizeof(T));
    std::memcpy(static_cast<void*>(&v), bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
  }
  template <bitwise_storable T>
  void get(std::vector<T>& v) {
    std::uint64_t n;
    get(n);
    if constexpr (std::is_empty_v<T>) { v.assign(n, T{}); return; }
    else {
      need(n * sizeof(T));
      v.resize(n);
      std::memcpy(static_cast<void*>(v.data()), bytes_.data() + pos_, n * sizeof(T));
      pos_ += n * sizeof(T);
    }
  }
  void get(std::string& s) {
    std::uint64_t n;
    get(n);
    need(n);
    s.assign(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
  }
  bool done() const { return pos_ == bytes_.size(); }

private:
  void need(std::size_t n) const {
    if (pos_ + n > bytes_.size()) throw checkpoint_error("checkpoint is truncated");
  }
  std::vector<unsigned char> bytes_;
  std::size_t pos_ = 0;
};

} // namespace granular

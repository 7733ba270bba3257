#pragma once
// Internal helpers shared by the file readers: whole-file input, line and byte cursors that know
// where they are, and number parsing that rejects NaN/Inf with the position.

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "vfreg/geometry/io/format_error.hpp"
#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry::io_detail {

// Reads the whole file; FormatError if it cannot be opened or read.
std::string read_file(const std::filesystem::path& path);
// Writes data to path through a temporary file and a rename, so a failed write leaves no torn file.
void write_file(const std::filesystem::path& path, std::string_view data);

// Splits on whitespace, and on commas too when `commas` is set. Empty fields are dropped.
std::vector<std::string_view> split(std::string_view line, bool commas = false);
std::string_view trim(std::string_view s);

// Appends the shortest decimal that reads back to the same double.
void append_number(std::string& out, double value);

class Lines {
 public:
  Lines(std::string file, std::string_view text) : file_(std::move(file)), text_(text) {}
  // Next line without its end-of-line; false at the end of the text.
  bool next(std::string_view& line);
  size_t number() const { return number_; }
  size_t offset() const { return pos_; }
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& what) const;

  double number_at(std::string_view token, std::string_view what) const;  // finite double
  long long integer_at(std::string_view token, std::string_view what) const;

 private:
  std::string file_;
  std::string_view text_;
  size_t pos_ = 0;
  size_t number_ = 0;
};

class Bytes {
 public:
  Bytes(std::string file, std::string_view data, size_t start)
      : file_(std::move(file)), data_(data), pos_(start) {}
  size_t offset() const { return pos_; }
  size_t remaining() const { return data_.size() - pos_; }
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& what) const;

  template <class T>
  T read(std::endian order, std::string_view what) {
    if (remaining() < sizeof(T)) {
      fail("file ends inside " + std::string(what) + " (" + std::to_string(sizeof(T)) +
           " bytes needed, " + std::to_string(remaining()) + " left)");
    }
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, data_.data() + pos_, sizeof(T));
    if (order != std::endian::native) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    T value;
    std::memcpy(&value, raw, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }

 private:
  std::string file_;
  std::string_view data_;
  size_t pos_;
};

// Appends a value in the given byte order.
template <class T>
void append_binary(std::string& out, T value, std::endian order) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (order != std::endian::native) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  }
  out.append(reinterpret_cast<const char*>(raw), sizeof(T));
}

// Merges bit-identical vertices of a triangle soup (STL) into an indexed mesh.
struct VertexWelder {
  std::vector<Vec3> vertices;
  std::int32_t index_of(const Vec3& v);

 private:
  struct Hash {
    size_t operator()(const Vec3& v) const;
  };
  struct Equal {
    bool operator()(const Vec3& a, const Vec3& b) const { return a == b; }
  };
  std::unordered_map<Vec3, std::int32_t, Hash, Equal> index_;
};

// Rows of `list` into an N×3 matrix.
Points to_points(const std::vector<Vec3>& list);

}  // namespace vfreg::geometry::io_detail

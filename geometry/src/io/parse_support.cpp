#include "parse_support.hpp"

#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <system_error>

namespace vfreg::geometry {

FormatError::FormatError(std::string file, std::string location, const std::string& what)
    : std::runtime_error(file + (location.empty() ? "" : ": " + location) + ": " + what),
      file_(std::move(file)),
      location_(std::move(location)) {}

namespace io_detail {

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))  // opens, but its "size" is nonsense
    throw FormatError(path.string(), "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FormatError(path.string(), "", std::string("cannot open: ") + std::strerror(errno));
  std::string data;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) throw FormatError(path.string(), "", "cannot read (not a regular file?)");
  data.resize(static_cast<size_t>(size));
  in.seekg(0);
  in.read(data.data(), size);
  if (!in) throw FormatError(path.string(), "", "read failed");
  return data;
}

void write_file(const std::filesystem::path& path, std::string_view data) {
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw FormatError(path.string(), "", std::string("cannot write: ") + std::strerror(errno));
    }
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw FormatError(path.string(), "", "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw FormatError(path.string(), "", "cannot replace the file: " + ec.message());
  }
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split(std::string_view line, bool commas) {
  std::vector<std::string_view> out;
  const char* seps = commas ? " \t\r\n,;" : " \t\r\n";
  size_t i = 0;
  while (i < line.size()) {
    const auto b = line.find_first_not_of(seps, i);
    if (b == std::string_view::npos) break;
    auto e = line.find_first_of(seps, b);
    if (e == std::string_view::npos) e = line.size();
    out.push_back(line.substr(b, e - b));
    i = e;
  }
  return out;
}

void append_number(std::string& out, double value) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, ec == std::errc() ? end : buf);
}

bool Lines::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  auto end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line = text_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++number_;
  return true;
}

void Lines::fail(const std::string& what) const {
  throw FormatError(file_, "line " + std::to_string(number_), what);
}

double Lines::number_at(std::string_view token, std::string_view what) const {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) {
    fail("expected a number for " + std::string(what) + ", found '" + std::string(token) + "'");
  }
  if (!std::isfinite(value)) fail(std::string(what) + " is NaN or infinite");
  return value;
}

long long Lines::integer_at(std::string_view token, std::string_view what) const {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) {
    fail("expected an integer for " + std::string(what) + ", found '" + std::string(token) + "'");
  }
  return value;
}

void Bytes::fail(const std::string& what) const {
  throw FormatError(file_, "byte " + std::to_string(pos_), what);
}

size_t VertexWelder::Hash::operator()(const Vec3& v) const {
  size_t h = 1469598103934665603ull;
  for (int i = 0; i < 3; ++i) {
    const double x = v[i] == 0.0 ? 0.0 : v[i];  // +0 and -0 weld
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

std::int32_t VertexWelder::index_of(const Vec3& v) {
  auto [it, fresh] = index_.try_emplace(v, static_cast<std::int32_t>(vertices.size()));
  if (fresh) vertices.push_back(v);
  return it->second;
}

Points to_points(const std::vector<Vec3>& list) {
  Points p(static_cast<Eigen::Index>(list.size()), 3);
  for (size_t i = 0; i < list.size(); ++i)
    p.row(static_cast<Eigen::Index>(i)) = list[i].transpose();
  return p;
}

}  // namespace io_detail
}  // namespace vfreg::geometry

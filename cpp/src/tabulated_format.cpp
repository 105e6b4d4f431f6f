// SPDX-License-Identifier: MIT
// The table file of a TabulatedWheel (tabulated_wheel.hpp; format in docs/model.md, "Tabulated wheel"):
// little-endian fields after a magic and the format version, an FNV-1a checksum at the end; compiled once into the
// library.

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <type_traits>

#include "terrawheel/tabulated_wheel.hpp"

namespace terrawheel {

namespace {

constexpr char magic[8] = {'T', 'W', 'T', 'A', 'B', 'L', 'E', '\0'};

struct Writer {
  std::string bytes;
  void raw(const char* p, std::size_t n) { bytes.append(p, n); }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) bytes.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  }
  void i32(int v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    u64(u);
  }
};
struct Reader {
  const std::string& bytes;
  std::size_t at;
  const std::string& name;
  std::uint64_t take(int n) {
    if (at + n > bytes.size()) throw TableFileError("TabulatedWheel::load: '" + name + "' is truncated");
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k) v |= std::uint64_t(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
    at += n;
    return v;
  }
  std::uint64_t u64() { return take(8); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(take(4)); }
  int i32() { return static_cast<int>(u32()); }
  double f64() {
    const std::uint64_t u = take(8);
    double v;
    std::memcpy(&v, &u, 8);
    return v;
  }
};
/// Every field of a record in the order of its FieldTable (the problem's, the box's, the resolution's): numbers as
/// f64, counts and readings as i32. A new field of the table is in the file without an edit here (and changes the
/// format: bump file_version).
template <class T>
void write_record(Writer& w, const T& record) {
  for_each_field(record, [&](const auto&, const auto& v) {
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>) w.f64(v);
    else w.i32(static_cast<int>(v));
  });
}
template <class T>
void read_record(Reader& r, T& record) {
  for_each_field(record, [&](const auto&, auto& v) {
    using M = std::decay_t<decltype(v)>;
    if constexpr (std::is_floating_point_v<M>) v = r.f64();
    else v = static_cast<M>(r.i32());
  });
}

std::uint64_t fnv1a(std::string_view s) noexcept {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

void TabulatedWheel::save(const std::string& path) const {
  const std::string bytes = serialise();
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw TableFileError("TabulatedWheel::save: cannot write '" + path + "'");
}

TabulatedWheel TabulatedWheel::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw TableFileError("TabulatedWheel::load: cannot open '" + path + "'");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return deserialise(bytes, path);
}

std::string TabulatedWheel::serialise() const {
  Writer w;
  w.raw(magic, sizeof magic);
  w.u32(file_version);
  write_record(w, problem_.wheel), write_record(w, problem_.terrain);
  write_record(w, problem_.options), write_record(w, problem_.numerics);
  write_record(w, box_), write_record(w, resolution_);
  for (const Half& h : halves_) {
    w.i32(static_cast<int>(h.end)), w.i32(static_cast<int>(h.z.size()));
    for (double v : h.z) w.f64(v);
    for (double v : h.top) w.f64(v);
    for (double v : h.coef) w.f64(v);
  }
  w.u64(fnv1a(w.bytes));
  return w.bytes;
}

TabulatedWheel TabulatedWheel::deserialise(const std::string& bytes, const std::string& name) {
  Reader r{bytes, 0, name};
  if (bytes.size() < sizeof magic + 12 || std::memcmp(bytes.data(), magic, sizeof magic) != 0)
    throw TableFileError("TabulatedWheel::load: '" + name + "' is not a terrawheel table file");
  r.at = sizeof magic;
  const std::uint32_t version = r.u32();
  if (version != file_version)
    throw TableFileError("TabulatedWheel::load: '" + name + "' has format version " + std::to_string(version) +
                         "; this terrawheel reads version " + std::to_string(file_version) +
                         (version < file_version ? " (rebuild the table: an older file lacks the braked half)" : ""));
  const std::size_t body = bytes.size() - 8;
  Reader tail{bytes, body, name};
  if (tail.u64() != fnv1a(std::string_view(bytes.data(), body)))
    throw TableFileError("TabulatedWheel::load: '" + name + "' is corrupt (checksum mismatch)");
  TabulatedWheel t;
  Problem& p = t.problem_;
  read_record(r, p.wheel), read_record(r, p.terrain), read_record(r, p.options), read_record(r, p.numerics);
  read_record(r, t.box_), read_record(r, t.resolution_);
  try {
    validate(p);
    check(t.box_, t.resolution_);
  } catch (const std::invalid_argument& e) {
    throw TableFileError("TabulatedWheel::load: '" + name + "' holds an invalid table: " + e.what());
  }
  t.set_axes();
  const std::size_t columns = static_cast<std::size_t>(t.w_.count()) * t.v_.count();
  for (Half& h : t.halves_) {
    const int end = r.i32(), nz = r.i32();
    try {
      detail::require(end >= 0 && end < status_count, "end", end, "a Status value");
      if (h.tabulated()) detail::require(nz >= 3 && nz <= 4096, "slip nodes", nz, "in [3, 4096]");
      else detail::require(nz == 0 && end == 0, "slip nodes", nz, "0 without a braked half");
    } catch (const std::invalid_argument& e) {
      throw TableFileError("TabulatedWheel::load: '" + name + "' holds an invalid table: " + e.what());
    }
    if (!h.tabulated()) continue;
    const std::size_t coefficients = static_cast<std::size_t>(t.panels()) * nz * t.cells() * fields2;
    if (r.at + 8 * (nz + columns + coefficients) > body)
      throw TableFileError("TabulatedWheel::load: '" + name + "' has the wrong size for its table");
    h.end = Status(end);
    h.fold = h.end == Status::Fold;
    h.z.resize(static_cast<std::size_t>(nz));
    for (double& v : h.z) v = r.f64();
    h.top.resize(columns);
    for (double& v : h.top) v = r.f64();
    h.coef.resize(coefficients);
    for (double& v : h.coef) v = r.f64();
    t.set_top(h);
  }
  if (r.at != body) throw TableFileError("TabulatedWheel::load: '" + name + "' has the wrong size for its table");
  return t;
}

}  // namespace terrawheel

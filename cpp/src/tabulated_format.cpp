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
  for (double v : {problem_.wheel.load, problem_.wheel.radius, problem_.wheel.width, problem_.wheel.peripheral_speed})
    w.f64(v);
  for (int k = 0; k < terrain_constant_count; ++k) w.f64(problem_.terrain.*terrain_constants<double>[k]);
  w.f64(problem_.terrain.rate_speed_min), w.f64(problem_.terrain.rate_speed_max);
  const ModelOptions& o = problem_.options;
  for (int v : {int(o.switch_point), int(o.velocity_effect), int(o.slip_sinkage), o.slip_sinkage_steps,
                int(o.compaction_speed), int(o.compaction_factor), int(o.rut_plate), int(o.eccentricity_moment),
                int(o.resultant_angle), int(o.corrected_entry), int(o.skid_sinkage), int(o.braking_efficiency)})
    w.i32(v);
  const NumericalOptions& n = problem_.numerics;
  w.i32(n.quadrature_nodes), w.f64(n.tolerance), w.i32(n.max_iterations), w.i32(n.max_evaluations);
  for (double v : {box_.slip_min, box_.slip_max, box_.load_min, box_.load_max, box_.speed_min, box_.speed_max})
    w.f64(v);
  const TableResolution& res = resolution_;
  for (int v : {res.slip_intervals, res.load_nodes, res.speed_nodes, res.load_panels, res.speed_panels}) w.i32(v);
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
  p.wheel.load = r.f64(), p.wheel.radius = r.f64(), p.wheel.width = r.f64(), p.wheel.peripheral_speed = r.f64();
  for (int k = 0; k < terrain_constant_count; ++k) p.terrain.*terrain_constants<double>[k] = r.f64();
  p.terrain.rate_speed_min = r.f64(), p.terrain.rate_speed_max = r.f64();
  ModelOptions& o = p.options;
  o.switch_point = SwitchPoint(r.i32()), o.velocity_effect = VelocityEffect(r.i32());
  o.slip_sinkage = SlipSinkage(r.i32()), o.slip_sinkage_steps = r.i32();
  o.compaction_speed = CompactionSpeed(r.i32()), o.compaction_factor = CompactionFactor(r.i32());
  o.rut_plate = RutPlate(r.i32()), o.eccentricity_moment = EccentricityMoment(r.i32());
  o.resultant_angle = ResultantAngle(r.i32()), o.corrected_entry = CorrectedEntry(r.i32());
  o.skid_sinkage = SkidSinkage(r.i32()), o.braking_efficiency = BrakingEfficiency(r.i32());
  NumericalOptions& n = p.numerics;
  n.quadrature_nodes = r.i32(), n.tolerance = r.f64(), n.max_iterations = r.i32(), n.max_evaluations = r.i32();
  TableBox& b = t.box_;
  b.slip_min = r.f64(), b.slip_max = r.f64();
  b.load_min = r.f64(), b.load_max = r.f64(), b.speed_min = r.f64(), b.speed_max = r.f64();
  TableResolution& res = t.resolution_;
  res.slip_intervals = r.i32(), res.load_nodes = r.i32(), res.speed_nodes = r.i32();
  res.load_panels = r.i32(), res.speed_panels = r.i32();
  try {
    validate(p);
    check(b, t.resolution_);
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
    h.top_coef = t.panel_coefficients(h.top.data(), 1, 1);
  }
  if (r.at != body) throw TableFileError("TabulatedWheel::load: '" + name + "' has the wrong size for its table");
  return t;
}

}  // namespace terrawheel

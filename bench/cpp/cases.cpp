// SPDX-License-Identifier: MIT
// Prints, as JSON, the engine's results on the SciPy baseline's cases (paper case, default model options):
// a warm-started sweep over the given slips (one Solver, from the rest state, each point from the previous)
// and cold solves (a new Solver each) at the given slips.
//
//   cases [--slips 0.02,0.04,...] [--cold 0.1,...] [--nodes 24] [--tol 1e-11]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>

namespace tw = terrawheel;

namespace {

std::vector<double> parse_list(const char* text) {
  std::vector<double> out;
  std::string s(text);
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t comma = s.find(',', pos);
    const std::string item = s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (!item.empty()) out.push_back(std::strtod(item.c_str(), nullptr));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

void number(double v) {
  if (std::isfinite(v))
    std::printf("%.17g", v);
  else
    std::printf("null");
}

void print_result(const tw::Result& r) {
  std::printf("{\"status\": \"%s\"", tw::to_string(r.status));
  for (const auto& f : tw::result_fields) {
    std::printf(", \"%s\": ", f.name);
    number(r.*f.member);
  }
  std::printf(", \"evaluations\": %d, \"iterations\": %d}", r.evaluations, r.iterations);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> slips, cold{0.1};
  for (int k = 1; k <= 15; ++k) slips.push_back(0.02 * k);
  tw::NumericalOptions numerics;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--slips")) {
      slips = parse_list(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--cold")) {
      cold = parse_list(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--nodes")) {
      numerics.quadrature_nodes = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--tol")) {
      numerics.tolerance = std::strtod(argv[i + 1], nullptr);
    } else {
      std::fprintf(stderr, "usage: cases [--slips a,b,...] [--cold a,...] [--nodes N] [--tol T]\n");
      return 2;
    }
  }
  const tw::Wheel wheel = tw::presets::muro1993_wheel();
  const tw::Terrain terrain = tw::presets::muro1993_terrain();
  std::printf("{\"quadrature_nodes\": %d, \"tolerance\": %.3g,\n \"sweep\": [", numerics.quadrature_nodes,
              numerics.tolerance);
  tw::Solver solver(wheel, terrain, {}, numerics);
  for (std::size_t k = 0; k < slips.size(); ++k) {
    std::printf(k ? ",\n  " : "\n  ");
    print_result(solver.try_solve(slips[k]));
  }
  std::printf("],\n \"cold\": [");
  for (std::size_t k = 0; k < cold.size(); ++k) {
    tw::Solver fresh(wheel, terrain, {}, numerics);
    std::printf(k ? ",\n  " : "\n  ");
    print_result(fresh.try_solve(cold[k]));
  }
  std::printf("]}\n");
  return 0;
}

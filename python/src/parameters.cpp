// SPDX-License-Identifier: MIT
// Wheel and Terrain.
#include "prelude.hpp"

namespace terrawheel::python {

template <>
struct Record<Wheel> {
  static constexpr const char* name = "Wheel";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      quantity("load", &Wheel::load, "N", "kN", "Axle load W [N]."),
      quantity("radius", &Wheel::radius, "m", "cm", "Wheel radius R [m]."),
      quantity("width", &Wheel::width, "m", "cm", "Wheel width B [m]."),
      quantity("peripheral_speed", &Wheel::peripheral_speed, "m/s", "cm/s", "Peripheral speed R*omega [m/s]."));
  static constexpr const char* doc = "A rigid wheel, in SI units. Every field is required and validated.";
};

template <>
struct Record<Terrain> {
  static constexpr const char* name = "Terrain";
  static constexpr bool required = true;
  static constexpr auto fields = std::make_tuple(
      quantity("kc1", &Terrain::kc1, "N/m^(n1+1)", "N/cm^(n1+1)", "Loading cohesive modulus [N/m^(n1+1)]."),
      quantity("kphi1", &Terrain::kphi1, "N/m^(n1+2)", "N/cm^(n1+2)", "Loading frictional modulus [N/m^(n1+2)]."),
      quantity("n1", &Terrain::n1, "-", "-", "Loading exponent [-]."),
      quantity("kc2", &Terrain::kc2, "N/m^(n2+1)", "N/cm^(n2+1)", "Unloading cohesive modulus [N/m^(n2+1)]."),
      quantity("kphi2", &Terrain::kphi2, "N/m^(n2+2)", "N/cm^(n2+2)", "Unloading frictional modulus [N/m^(n2+2)]."),
      quantity("n2", &Terrain::n2, "-", "-", "Unloading exponent [-]."),
      quantity("lam", &Terrain::lam, "(m/s)^-kappa", "(cm/s)^-kappa",
               "Velocity-effect coefficient lambda [(m/s)^-kappa]."),
      quantity("kappa", &Terrain::kappa, "-", "-", "Velocity-effect exponent [-]."),
      quantity("v0", &Terrain::v0, "m/s", "cm/s", "Quasi-static loading speed of the plate test [m/s]."),
      quantity("ca", &Terrain::ca, "Pa", "kPa", "Adhesion [Pa]."),
      quantity("tan_phi", &Terrain::tan_phi, "-", "-", "Tangent of the soil-wheel friction angle [-]."),
      quantity("a", &Terrain::a, "1/m", "1/cm", "Shear-deformation coefficient of eq. 19 [1/m]."),
      quantity("c0", &Terrain::c0, "m Pa^-c1 m^-c2", "cm kPa^-c1 cm^-c2",
               "Slip-sinkage coefficient of eq. 23 [m Pa^-c1 m^-c2]."),
      quantity("c1", &Terrain::c1, "-", "-", "Slip-sinkage pressure exponent [-]."),
      quantity("c2", &Terrain::c2, "-", "-", "Slip-sinkage slip exponent [-]."),
      optional_quantity("rate_speed_min", &Terrain::rate_speed_min, "m/s", "cm/s",
                        "Slowest loading speed of the dynamic plate tests behind lam and kappa [m/s]; NaN: unknown."),
      optional_quantity("rate_speed_max", &Terrain::rate_speed_max, "m/s", "cm/s",
                        "Fastest loading speed of those tests [m/s]; NaN: unknown. Results whose loading speed "
                        "exceeds it carry Warning.RATE_LAW_EXTRAPOLATED."));
  static constexpr const char* doc =
      "Terrain constants from plate loading/unloading, plate traction and slip-sinkage tests, in SI units.\n"
      "Every field but the rate-law speed range is required; all are validated.";
};

void register_parameters(py::module_& m) {
  bind_record<Wheel>(m);
  bind_record<Terrain>(m);
}

}  // namespace terrawheel::python

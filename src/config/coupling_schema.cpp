/// The [coupling] table and the cross-checks of a coupled case (coupling_schema.hpp).
#include "config/coupling_schema.hpp"

#include <fmt/format.h>

#include <cmath>

#include "config/key_tables.hpp"
#include "core/error.hpp"

namespace tumble::config {

const KeyTable<CouplingParams>& coupling_keys() {
  using C = CouplingParams;
  static const KeyTable<C> keys = {
      enum_key("loads", &C::loads, "hydrodynamic loads: AP1 (lebedev) or AP2 (staircase)"),
      enum_key("staircase_traction", &C::staircase_traction,
               "the traction of AP2's faces (loads = 'staircase' only)"),
      bool_key("blend_inside", &C::blend_inside,
               "(P27) area-fraction blend on inside faces next to the fluid"),
      bool_key("blend_outside", &C::blend_outside,
               "(P28) constrain the boundary-element faces outside the particle"),
      // Written only with blend_outside: the reader refuses the rule without it
      // (finish_coupled_case).
      written_if(
          enum_key("outside_rule", &C::outside_rule, "how the faces of blend_outside are set"),
          std::function<bool(const C&)>([](const C& c) { return c.blend_outside; })),
      number_key("bin_edge", &C::bin_edge, Need::defaulted, non_negative(),
                 "element-bin cell edge [m]; 0 = two element sizes per level"),
      bool_key("semi_implicit_drag", &C::semi_implicit_drag,
               "the held fluid force corrected by -k (U - U^n) in the DEM sub-cycle"),
  };
  return keys;
}

}  // namespace tumble::config

namespace tumble::config::schema {

CouplingParams read_coupling(TableReader& r) {
  CouplingParams c;
  read_keys(r, coupling_keys(), c);
  r.finish();
  return c;
}

void finish_coupled_case(CaseParams& p) {
  const FluidParams& f = *p.fluid;
  auto fail = [&](const std::string& key, const std::string& what) {
    throw core::InputError(p.source_file, p.line_of(key), key, what);
  };
  if (f.time.cfl)
    fail("fluid.time.cfl",
         "not used by a coupled case: its fluid steps are fixed whole multiples of dem.dt "
         "(the DEM sub-cycles each fluid step); remove the key and choose fluid.time.dt");
  if (f.time.scheme == fluid::TimeScheme::steady)
    fail("fluid.time.scheme",
         "'steady' is for fluid-only cases (the particles move the fluid every step); choose a "
         "time scheme");
  if (f.time.steady_tol)
    fail("fluid.time.steady_tol",
         "not used by a coupled case (the particles move: the run goes to run.t_end)");
  const double ratio = f.time.dt / p.dem.dt;
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    fail("fluid.time.dt",
         fmt::format("the fluid step {} s must be a whole multiple of the DEM step dem.dt = {} s "
                     "(the DEM sub-cycles each fluid step; the ratio is {:.9g})",
                     f.time.dt, p.dem.dt, ratio));
  if (p.run.t_end < f.time.dt)
    fail("run.t_end", fmt::format("the end time {} s is shorter than one fluid step "
                                  "fluid.time.dt = {} s",
                                  p.run.t_end, f.time.dt));
  if (!p.coupling.blend_outside && p.line_of("coupling.outside_rule") > 0)
    fail("coupling.outside_rule",
         "has no effect with coupling.blend_outside = false (the faces outside the particles "
         "are then not constrained): remove one of the two keys");
  if (p.line_of("dem.fluid_density") > 0) {
    if (p.dem.fluid_density != f.density)
      fail("dem.fluid_density",
           fmt::format("{} kg/m^3 differs from fluid.density = {} kg/m^3; in a coupled case the "
                       "buoyancy (rho - rho_f) V b uses the fluid's density: leave the key out "
                       "or give the same value",
                       p.dem.fluid_density, f.density));
  } else {
    p.dem.fluid_density = f.density;
  }
}

}  // namespace tumble::config::schema

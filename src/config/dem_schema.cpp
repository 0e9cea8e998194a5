/// Schema of [dem]: time step, gravity, domain, contact-model slots (DESIGN.md section 6),
/// integrator (seed 5.2), neighbour search (seed 5.3), materials (seed (P6)-(P21) parameters)
/// and the work of adhesion per material pair W_PP.
#include "config/dem_schema.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "config/key_tables.hpp"

namespace tumble::config {

const KeyTable<dem::DemParams>& dem_keys() {
  using D = dem::DemParams;
  static const KeyTable<D> keys = {
      number_key("dt", &D::dt, Need::required, positive(), "DEM time step dt_D [s]"),
      vec3_key("gravity", &D::gravity, Need::defaulted, "body acceleration b in (P3) [m/s^2]"),
      number_key("fluid_density", &D::fluid_density, Need::defaulted, non_negative(),
                 "rho_f of the buoyancy (rho - rho_f) V b (P3) [kg/m^3]; 0 = dry"),
      vec3_key("domain_min", &D::domain_min, Need::required, "lower corner of the domain [m]"),
      vec3_key("domain_max", &D::domain_max, Need::required,
               "upper corner of the domain [m] (each component > domain_min's)"),
  };
  return keys;
}

const KeyTable<dem::ContactModelParams>& contact_keys() {
  using C = dem::ContactModelParams;
  static const KeyTable<C> keys = {
      enum_key("normal", &C::normal, "Hertz + JKR adhesion (P7)-(P12)"),
      enum_key("damping", &C::damping, "viscous normal force (P13)"),
      enum_key("tangential", &C::tangential, "spring-dashpot with Coulomb slider (P14)-(P16)"),
      enum_key("rolling", &C::rolling, "rolling spring-dashpot-slider (P17)-(P21)"),
  };
  return keys;
}

const KeyTable<dem::IntegratorParams>& integrator_keys() {
  using I = dem::IntegratorParams;
  static const KeyTable<I> keys = {
      enum_key("kind", &I::kind, "Gear predictor-corrector or velocity Verlet"),
      integer_key("gear_order_translation", &I::gear_order_translation, Need::defaulted, 3, 5,
                  "Gear order for translation"),
      integer_key("gear_order_rotation", &I::gear_order_rotation, Need::defaulted, 3, 5,
                  "Gear order for rotation"),
  };
  return keys;
}

const KeyTable<dem::NeighbourParams>& neighbour_keys() {
  using N = dem::NeighbourParams;
  static const KeyTable<N> keys = {
      number_key("skin", &N::skin, Need::defaulted, non_negative(),
                 "Verlet skin v_d [m]; 0 = 0.1 x the largest particle diameter"),
      number_key("rebuild_fraction", &N::rebuild_fraction, Need::defaulted,
                 Bound{0.0, 1.0, true, false},
                 "rebuild when the largest displacement reaches this fraction of the skin"),
  };
  return keys;
}

const KeyTable<dem::MaterialParams>& material_keys() {
  using M = dem::MaterialParams;
  static const KeyTable<M> keys = {
      string_key("name", &M::name, "material name (unique)", Need::required),
      number_key("youngs_modulus", &M::youngs_modulus, Need::required, positive(), "E [Pa]"),
      number_key("poisson_ratio", &M::poisson_ratio, Need::defaulted, Bound{-1.0, 0.5, true, true},
                 "nu"),
      number_key("density", &M::density, Need::required, positive(), "rho [kg/m^3]"),
      number_key("friction_static", &M::friction_static, Need::defaulted, non_negative(),
                 "mu_s (P15), >= friction_dynamic"),
      number_key("friction_dynamic", &M::friction_dynamic, Need::defaulted, non_negative(),
                 "mu_d (P16)"),
      number_key("tangential_stiffness", &M::tangential_stiffness, Need::defaulted, non_negative(),
                 "c^t (P14) [N/m]; > 0 with tangential = 'spring_coulomb'"),
      number_key("tangential_damping", &M::tangential_damping, Need::defaulted, non_negative(),
                 "d^t (P14) [N s/m]"),
      number_key("rolling_stiffness", &M::rolling_stiffness, Need::defaulted, non_negative(),
                 "c^phi (P17) [N m/rad]; > 0 with rolling = 'spring_slider'"),
      number_key("rolling_damping", &M::rolling_damping, Need::defaulted, non_negative(),
                 "d^phi (P17) [N m s/rad]"),
      number_key("rolling_critical_torque", &M::rolling_critical_torque, Need::defaulted,
                 non_negative(), "M_c^r (P20) [N m]"),
      number_key("dissipative_factor", &M::dissipative_factor, Need::defaulted, non_negative(),
                 "A of the Brilliantov dissipation (P13) [s]"),
  };
  return keys;
}

const KeyTable<dem::AdhesionParams>& adhesion_keys() {
  using A = dem::AdhesionParams;
  static const KeyTable<A> keys = {
      custom_key<A>(
          "materials", "required", "2 material names (may be equal)", "the pair",
          [](TableReader& r, A& a) {
            const std::vector<std::string> names = r.strings("materials", 2);
            a.material_a = names[0];
            a.material_b = names[1];
          },
          [](const A& a) {
            return "[" + toml_text::str(a.material_a) + ", " + toml_text::str(a.material_b) + "]";
          }),
      number_key("work_of_adhesion", &A::work_of_adhesion, Need::required, non_negative(),
                 "W_PP (P8)-(P12) [J/m^2]"),
  };
  return keys;
}

}  // namespace tumble::config

namespace tumble::config::schema {

namespace {

void read_contact(TableReader r, dem::ContactModelParams& c) {
  read_keys(r, contact_keys(), c);
  r.finish();
  if (c.normal == dem::NormalLaw::none) {
    // Damping (P13) needs the contact radius, friction (P15) and rolling (P20) the normal force.
    std::string on;
    auto slot = [&](bool active, const char* name) {
      if (active) on += (on.empty() ? "" : ", ") + std::string(name);
    };
    slot(c.damping != dem::NormalDamping::none, "damping");
    slot(c.tangential != dem::TangentialLaw::none, "tangential");
    slot(c.rolling != dem::RollingLaw::none, "rolling");
    if (!on.empty())
      r.fail("normal", "'none' leaves no normal force, but the slots " + on +
                           " depend on it: set them to 'none' as well");
  }
}

dem::MaterialParams read_material(TableReader r, const dem::ContactModelParams& c) {
  dem::MaterialParams m;
  m.line = r.line();
  read_keys(r, material_keys(), m);
  r.finish();
  if (m.friction_dynamic > m.friction_static) {
    const bool dyn_given = r.has("friction_dynamic");
    r.fail(dyn_given ? "friction_dynamic" : "friction_static",
           fmt::format("friction_dynamic mu_d = {}{} must not exceed friction_static mu_s = {}{}",
                       m.friction_dynamic, dyn_given ? "" : " (default)", m.friction_static,
                       r.has("friction_static") ? "" : " (default)"));
  }
  // The spring-slider laws divide by their stiffness in the slip branch ((P16), (P21)).
  if (c.tangential != dem::TangentialLaw::none && !(m.tangential_stiffness > 0))
    r.fail("tangential_stiffness",
           "must be > 0 when dem.contact.tangential = 'spring_coulomb' (or switch it to 'none')");
  if (c.rolling != dem::RollingLaw::none && !(m.rolling_stiffness > 0))
    r.fail("rolling_stiffness",
           "must be > 0 when dem.contact.rolling = 'spring_slider' (or switch it to 'none')");
  return m;
}

void read_adhesion(TableReader& dem, dem::DemParams& out) {
  for (TableReader r : dem.tables("adhesion")) {
    dem::AdhesionParams a;
    a.line = r.line();
    read_keys(r, adhesion_keys(), a);
    material_index(out, r, "materials", a.material_a);
    material_index(out, r, "materials", a.material_b);
    r.finish();
    for (const dem::AdhesionParams& b : out.adhesion) {
      const bool same = (a.material_a == b.material_a && a.material_b == b.material_b) ||
                        (a.material_a == b.material_b && a.material_b == b.material_a);
      if (same)
        r.fail("materials", fmt::format("the pair ('{}', '{}') is already given at line {}",
                                        a.material_a, a.material_b, b.line));
    }
    out.adhesion.push_back(a);
  }
}

}  // namespace

int material_index(const dem::DemParams& dem, TableReader& r, std::string_view key,
                   const std::string& name) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < dem.materials.size(); ++i) {
    if (dem.materials[i].name == name) return static_cast<int>(i);
    names.push_back(dem.materials[i].name);
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
  const std::string guess = closest_match(name, names);
  r.fail(key, "unknown material '" + name +
                  "'; defined in [[dem.materials]]: " + (list.empty() ? "none" : list) +
                  (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
}

void read_dem(TableReader& d, dem::DemParams& out) {
  read_keys(d, dem_keys(), out);
  for (int c = 0; c < 3; ++c)
    if (!(out.domain_max[c] > out.domain_min[c]))
      d.fail("domain_max", fmt::format("component {} ({}) must be > domain_min's ({})", c,
                                       out.domain_max[c], out.domain_min[c]));
  read_contact(d.table("contact"), out.contact);
  read_table(d.table("integrator"), integrator_keys(), out.integrator);
  read_table(d.table("neighbours"), neighbour_keys(), out.neighbours);

  for (TableReader r : d.tables("materials")) {
    dem::MaterialParams m = read_material(r, out.contact);
    for (const dem::MaterialParams& other : out.materials)
      if (other.name == m.name)
        r.fail("name",
               fmt::format("material '{}' is already defined at line {}", m.name, other.line));
    out.materials.push_back(std::move(m));
  }
  if (out.materials.empty() && !d.has("materials")) {
    // Unknown keys first: a misspelt [[dem.materials]] should be reported as such.
    d.declare({"adhesion", "walls", "particles", "fill", "track"});
    d.finish();
  }
  if (out.materials.empty())
    d.fail("materials", "at least one material is required: add a [[dem.materials]] table");

  read_adhesion(d, out);
  read_walls(d, out);
  read_particle_sources(d, out);
  d.finish();
  if (!out.particle_file && out.fills.empty())
    d.fail("", "the case has no particles: add [dem.particles] file = \"...\" or [[dem.fill]]");
}

}  // namespace tumble::config::schema

/// PairTable: combination rules (documented in pair_table.hpp) and the adhesion lookup.
#include "dem/contact/pair_table.hpp"

#include <cmath>

#include "core/error.hpp"

namespace tumble::dem::contact {

PairProperties PairTable::combine(const MaterialParams& a, const MaterialParams& b) {
  const auto mean = [](double x, double y) { return 0.5 * (x + y); };
  PairProperties p;
  const double compliance = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                            (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
  p.youngs_modulus = 1.0 / compliance;
  p.work_of_adhesion = 0.0;
  p.dissipative_factor = mean(a.dissipative_factor, b.dissipative_factor);
  p.friction_static = mean(a.friction_static, b.friction_static);
  p.friction_dynamic = mean(a.friction_dynamic, b.friction_dynamic);
  p.tangential_stiffness = mean(a.tangential_stiffness, b.tangential_stiffness);
  p.tangential_damping = mean(a.tangential_damping, b.tangential_damping);
  p.rolling_stiffness = mean(a.rolling_stiffness, b.rolling_stiffness);
  p.rolling_damping = mean(a.rolling_damping, b.rolling_damping);
  p.rolling_critical_torque = mean(a.rolling_critical_torque, b.rolling_critical_torque);
  return p;
}

int PairTable::material_index(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

PairTable::PairTable(const std::vector<MaterialParams>& materials,
                     const std::vector<AdhesionParams>& adhesion)
    : materials_(materials), count_(materials.size()) {
  for (const auto& m : materials_) {
    if (!(m.youngs_modulus > 0.0) || !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5)) {
      throw core::Error("pair table: material '" + m.name +
                        "' needs youngs_modulus > 0 and poisson_ratio in (-1, 0.5)");
    }
  }
  table_.resize(count_ * count_);
  for (std::size_t i = 0; i < count_; ++i) {
    for (std::size_t j = 0; j < count_; ++j) {
      table_[i * count_ + j] = combine(materials_[i], materials_[j]);
    }
  }
  std::vector<bool> set(count_ * count_, false);
  for (const auto& ad : adhesion) {
    const int a = material_index(ad.material_a);
    const int b = material_index(ad.material_b);
    if (a < 0 || b < 0) {
      throw core::Error("pair table: adhesion entry names unknown material '" +
                        (a < 0 ? ad.material_a : ad.material_b) + "'");
    }
    if (!(ad.work_of_adhesion >= 0.0) || !std::isfinite(ad.work_of_adhesion)) {
      throw core::Error("pair table: adhesion " + ad.material_a + "-" + ad.material_b +
                        " needs work_of_adhesion >= 0");
    }
    const std::size_t ab = static_cast<std::size_t>(a) * count_ + static_cast<std::size_t>(b);
    const std::size_t ba = static_cast<std::size_t>(b) * count_ + static_cast<std::size_t>(a);
    if (set[ab] && table_[ab].work_of_adhesion != ad.work_of_adhesion) {
      throw core::Error("pair table: two adhesion entries for " + ad.material_a + "-" +
                        ad.material_b + " with different work_of_adhesion");
    }
    table_[ab].work_of_adhesion = table_[ba].work_of_adhesion = ad.work_of_adhesion;
    set[ab] = set[ba] = true;
  }
}

}  // namespace tumble::dem::contact

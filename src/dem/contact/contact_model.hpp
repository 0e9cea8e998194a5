/// ContactModel: one contact = four fixed slots evaluated in a fixed order (DESIGN.md section 6,
/// the slot idea of LAMMPS GRANULAR): normal (Hertz + JKR, (P7)-(P12)), damping (Brilliantov,
/// (P13)), tangential (spring-dashpot-Coulomb, (P14)-(P16)), rolling (spring-dashpot-slider,
/// (P17)-(P21)). Each slot is an enum chosen per case; a switch per slot, no virtual call, no
/// allocation: evaluate() is inline and is called once per contact and DEM step. The same
/// model serves particle-particle and particle-wall contacts (wall: 1/R_j = 0).
///
/// Existence of a contact (JKR hysteresis, seed text below (P10)), with delta_c from
/// detachment_distance() (0 for W = 0):
///   not bonded: contact forms when delta >= 0 (then HistoryFlag::bonded is set);
///   bonded:     contact persists while delta >= -delta_c.
/// Otherwise the result is inactive (all zero) and the history is reset to empty.
/// Sign conventions (contact_types.hpp): n from j to i, F^n > 0 repulsive, force_i is the
/// total force on i (j receives -force_i), torque_i / torque_j the torques on i and j.
#pragma once

#include <string>

#include "core/force_inline.hpp"
#include "dem/contact/contact_types.hpp"
#include "dem/contact/normal_jkr.hpp"
#include "dem/contact/rolling_resistance.hpp"
#include "dem/contact/tangential_coulomb.hpp"
#include "dem/dem_settings.hpp"

namespace tumble::dem::contact {

class ContactModel {
 public:
  /// Throws core::Error for invalid slot combinations (damping, tangential or rolling
  /// without a normal law).
  explicit ContactModel(const ContactModelParams& params);

  ContactResult evaluate(const ContactGeometry& g, const PairProperties& p, ContactHistory& h,
                         double dt) const;

  /// delta_c for an adhesive pair (W > 0), 0 otherwise: the largest separation (-delta) at
  /// which a bonded contact still exists. Neighbour lists must reach at least this far.
  static double detachment_distance(double radius_eff, const PairProperties& p) {
    return jkr_scales(radius_eff, p.youngs_modulus, p.work_of_adhesion).delta_c;
  }

  /// One line per slot with the law and its equations, e.g. for the start-up summary.
  std::string describe() const;

  const ContactModelParams& params() const { return params_; }

 private:
  ContactModelParams params_;
  bool normal_ = true, damping_ = true, tangential_ = true, rolling_ = true;
};

TUMBLE_FORCE_INLINE ContactResult ContactModel::evaluate(const ContactGeometry& g,
                                                         const PairProperties& p, ContactHistory& h,
                                                         double dt) const {
  ContactResult r;
  const double delta = g.overlap;
  // A bonded contact has its a0 cached (normal_hertz_jkr), so delta_c costs no cube root.
  const auto delta_c = [&] {
    return h.jkr_a0 > 0.0 ? h.jkr_a0 * h.jkr_a0 / (kCbrt48 * g.radius_eff)
                          : detachment_distance(g.radius_eff, p);
  };
  const bool exists =
      normal_ && (delta >= 0.0 || (h.has(HistoryFlag::bonded) && -delta <= delta_c()));
  if (!exists) {
    h = ContactHistory{};
    return r;
  }
  h.set(HistoryFlag::bonded, true);
  const NormalForce fn = normal_hertz_jkr(delta, g.overlap_rate, g.radius_eff, p, damping_, &h);
  r.normal_force = fn.force;
  r.force_i = fn.force * g.normal;
  if (tangential_) {
    const Vec3 ft = tangential_coulomb_vt(g.normal, g.velocity_tangential, fn.force, p, dt, h);
    r.force_i += ft;
    contact_point_torques(g.normal, ft, g.radius_i, g.radius_j, r.torque_i, r.torque_j);
  }
  if (rolling_) {
    const Vec3 m = rolling_resistance(g, g.velocity_tangential, p, dt, h);
    r.torque_i += m;
    r.torque_j -= m;
  }
  r.active = true;
  return r;
}

}  // namespace tumble::dem::contact

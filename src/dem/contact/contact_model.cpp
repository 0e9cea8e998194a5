/// ContactModel set-up: slot validation and the human-readable description of the model.
#include "dem/contact/contact_model.hpp"

#include "core/error.hpp"

namespace tumble::dem::contact {

ContactModel::ContactModel(const ContactModelParams& params) : params_(params) {
  normal_ = params.normal == NormalLaw::hertz_jkr;
  damping_ = params.damping == NormalDamping::brilliantov;
  tangential_ = params.tangential == TangentialLaw::spring_coulomb;
  rolling_ = params.rolling == RollingLaw::spring_slider;
  if (!normal_ && damping_) {
    throw core::Error("contact model: normal damping 'brilliantov' needs a normal law");
  }
  if (!normal_ && tangential_) {
    throw core::Error(
        "contact model: tangential law 'spring_coulomb' needs a normal law (Coulomb limit "
        "mu |F^n|)");
  }
  if (!normal_ && rolling_) {
    throw core::Error("contact model: rolling law 'spring_slider' needs a normal law");
  }
}

std::string ContactModel::describe() const {
  std::string s = "contact model\n";
  s += normal_ ? "  normal:     hertz_jkr (Hertz (P7) + JKR adhesion (P8)-(P12); W = 0: Hertz)\n"
               : "  normal:     none (no contacts)\n";
  s += damping_ ? "  damping:    brilliantov (viscoelastic, A a' dF/da (P13))\n"
                : "  damping:    none\n";
  s += tangential_
           ? "  tangential: spring_coulomb (spring-dashpot, Coulomb mu_s/mu_d slider, return "
             "mapping (P14)-(P16))\n"
           : "  tangential: none\n";
  s += rolling_ ? "  rolling:    spring_slider (spring-dashpot-slider, Kuhn-Bagi rolling "
                  "velocity (P17)-(P21))\n"
                : "  rolling:    none\n";
  return s;
}

}  // namespace tumble::dem::contact

#pragma once
// Rigid-viscoplastic, pressure-sensitive Drucker-Prager material (seed eq. 3.69), as docs/design.md
// section 4 settles it:
//   sigma_D = mu_f d,  mu_f = 2/3 [mu + alpha p+ tan(phi) (1 - exp(-N g)) / g],
//   g = sqrt(2/3 d:d),  p+ = max(p, 0),  and mu_f -> 2/3 (mu + alpha p+ tan(phi) N) at g -> 0.
// In simple shear at rate gdot (d_xy = d_yx = gdot / 2, d:d = gdot^2 / 2, g = gdot / sqrt(3)) the
// shear stress is mu_f gdot / 2 = (mu gdot + alpha p tan(phi) (1 - exp(-N g)) sqrt(3)) / 3, whose
// rate-independent part is alpha p tan(phi) / sqrt(3). The stress is coaxial with the rate, so
// the normal stress on the shear plane is p: with alpha = sqrt(3), the default, tau / sigma_n =
// tan(phi), and phi is the angle a shear box or an infinite slope measures. The law is
// sqrt(J2) = eta p with eta = alpha tan(phi) / sqrt(3); a Drucker-Prager cone fitted to
// Mohr-Coulomb elsewhere takes alpha = sqrt(3) eta / tan(phi):
// - triaxial compression, the outer cone, eta = 2 sqrt(3) sin(phi) / (3 - sin(phi)):
//   alpha = 6 cos(phi) / (3 - sin(phi));
// - triaxial extension, the inner cone, eta = 2 sqrt(3) sin(phi) / (3 + sin(phi)):
//   alpha = 6 cos(phi) / (3 + sin(phi));
// - plane strain at zero dilatancy, eta = sin(phi): alpha = sqrt(3) cos(phi).
// alpha = 1 is the thesis' form, with which its friction angles were set: phi = 34 deg then
// shears like 21 deg.
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/types.hpp"
#include "model/bingham.hpp"

namespace frana::model::frictional {

struct Parameters {
    real viscosity = 0;                     ///< mu, Pa s, > 0
    real friction_angle = 0;                ///< phi, degrees, in (0, 90)
    real yield_alpha = std::numbers::sqrt3; ///< alpha, > 0
    real regularisation = 1000;             ///< N, s, > 0
};

inline void check(const Parameters& p, const std::string& where) {
    if (!(p.viscosity > 0))
        throw_input_error("", fmt::format("{}.viscosity", where), "must be positive",
                          "mu > 0 Pa s");
    if (!(p.friction_angle > 0 && p.friction_angle < 90))
        throw_input_error("", fmt::format("{}.friction_angle", where), "is out of range",
                          "0 < phi < 90 degrees");
    if (!(p.yield_alpha > 0))
        throw_input_error("", fmt::format("{}.yield_alpha", where), "must be positive",
                          "alpha > 0");
    if (!(p.regularisation > 0)) throw_input_error("", "numerics.N", "must be positive", "N > 0 s");
}

/// The shear-rate measure of the law, g = sqrt(2/3 d:d), from d:d.
[[nodiscard]] inline real shear_measure(real d_dot_d) {
    return std::sqrt(2.0 / 3.0 * d_dot_d);
}

/// mu_f of sigma_D = mu_f d, for g = sqrt(2/3 d:d) and pressure p (compression positive).
[[nodiscard]] inline real mu_f(const Parameters& prm, real g, real p) {
    const real tan_phi = std::tan(prm.friction_angle * std::numbers::pi / 180.0);
    const real p_plus = std::max(p, 0.0);
    return 2.0 / 3.0 *
           (prm.viscosity + prm.yield_alpha * p_plus * tan_phi *
                                bingham::regularised_inverse(prm.regularisation, g));
}

/// The effective viscosity mu_e of sigma_D = 2 mu_e d, i.e. mu_f / 2.
[[nodiscard]] inline real effective_viscosity(const Parameters& prm, real g, real p) {
    return 0.5 * mu_f(prm, g, p);
}

} // namespace frana::model::frictional

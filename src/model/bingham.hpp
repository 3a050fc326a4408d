#pragma once
// Regularised Bingham fluid (Papanastasiou), docs/design.md section 4:
//   sigma_D = 2 mu_a d,  mu_a = mu + tau0 (1 - exp(-N g)) / g,  g = sqrt(2 d:d).
// In simple shear (g = shear rate) the shear stress is mu g + tau0 (1 - exp(-N g)): the yield
// stress tau0 is reached once N g >> 1. At g -> 0 mu_a tends to mu + tau0 N.
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/types.hpp"

namespace frana::model::bingham {

struct Parameters {
    real viscosity = 0;         ///< plastic viscosity mu, Pa s, > 0
    real yield_stress = 0;      ///< tau0, Pa, >= 0
    real regularisation = 1000; ///< N, s, > 0
};

inline void check(const Parameters& p, const std::string& where) {
    if (!(p.viscosity > 0))
        throw_input_error("", fmt::format("{}.viscosity", where), "must be positive",
                          "mu > 0 Pa s");
    if (!(p.yield_stress >= 0))
        throw_input_error("", fmt::format("{}.yield_stress", where), "must not be negative",
                          "tau0 >= 0 Pa");
    if (!(p.regularisation > 0)) throw_input_error("", "numerics.N", "must be positive", "N > 0 s");
}

/// (1 - exp(-N g)) / g, with its limit N at g -> 0 (series below N g = 1e-6).
[[nodiscard]] inline real regularised_inverse(real N, real g) {
    const real x = N * g;
    return x < 1e-6 ? N * (1 - 0.5 * x) : -std::expm1(-x) / g;
}

/// The effective viscosity mu_e = mu_a of sigma_D = 2 mu_e d, for g = sqrt(2 d:d).
[[nodiscard]] inline real effective_viscosity(const Parameters& p, real g) {
    return p.viscosity + p.yield_stress * regularised_inverse(p.regularisation, g);
}

} // namespace frana::model::bingham

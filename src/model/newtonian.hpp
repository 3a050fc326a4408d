#pragma once
// Newtonian fluid (docs/design.md section 4): sigma_D = 2 mu d.
#include <string>

#include "core/error.hpp"
#include "core/types.hpp"

namespace frana::model::newtonian {

struct Parameters {
    real viscosity = 0; ///< mu, Pa s, > 0
};

/// Throws InputError naming `where` (e.g. "material[1]") for parameters out of range.
inline void check(const Parameters& p, const std::string& where) {
    if (!(p.viscosity > 0))
        throw_input_error("", fmt::format("{}.viscosity", where), "must be positive",
                          "mu > 0 Pa s");
}

/// The effective viscosity mu_e of sigma_D = 2 mu_e d.
[[nodiscard]] inline real effective_viscosity(const Parameters& p) {
    return p.viscosity;
}

} // namespace frana::model::newtonian

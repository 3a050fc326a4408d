#pragma once
// The Navier slip law with a pressure-dependent friction threshold (docs/design.md section 4,
// seed 5.18-5.39): the tangential traction a sliding surface exerts on the material slipping
// over it at velocity u_slip,
//   t = -(1/beta~) u_slip,  1/beta~ = mu_b / h_slip + sigma_n tan(phi_b) (1 - exp(-N_s |u|)) / |u|,
// with mu_b the material's apparent viscosity with its friction angle replaced by phi_b and
// sigma_n the normal stress on the surface. h_slip = 0 is no-slip (the solver holds such nodes
// at rest instead). The laws of a case are given per surface and material ([[basal]].slip,
// model::SlipLaw); this file evaluates them.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/types.hpp"
#include "model/Material.hpp"
#include "model/SlidingSurface.hpp"

namespace frana::model {

/// A material's slip law on one surface, ready to evaluate.
struct BasalSlip {
    bool defined = false;    ///< the case gives a law for this material on this surface
    real h_slip = 0;         ///< slip length, m
    real tan_phi = 0;        ///< tan(phi_b)
    Material basal_material; ///< the material with phi replaced by phi_b: its mu is mu_b
};

/// The laws of every material on every surface, [surface][material]; entries the case does
/// not give are not `defined`.
[[nodiscard]] std::vector<std::vector<BasalSlip>>
basal_slip_table(const std::vector<SlidingSurface>& surfaces, const MaterialTable& materials);

/// mu_b / h_slip of the law at an element's d:d and mean pressure: the viscous part of 1/beta~.
[[nodiscard]] real viscous_slip(const BasalSlip& law, real regularisation, real d_dot_d, real p);

/// The threshold's regularised factor (1 - exp(-N_s u)) / u, and its limit N_s at u -> 0.
[[nodiscard]] inline real friction_factor(real N_slip, real u) {
    const real x = N_slip * u;
    return x > 1e-12 ? -std::expm1(-x) / u : N_slip;
}

/// The normal stress sigma_n the friction threshold rests on: the compressive normal traction
/// the mass exerts on the surface at a basal node, the pressure the momentum predictor carries
/// there plus the no-flux penalty's reaction per unit area (-penalty v.n, with v.n < 0 where the
/// mass presses on the surface), not below 0. The reaction holds what the pressure alone leaves
/// out: the viscous and frictional normal stress, which under a stiff or slowly shearing mass
/// carries most of its weight, and the weight resting on the rim of a mass, where the free
/// surface makes p small. Summed over the basal nodes under a mass at rest or sliding it is the
/// mass's normal weight.
[[nodiscard]] inline real basal_normal_stress(real pressure, real reaction) {
    return std::max(pressure + reaction, 0.0);
}

/// 1/beta~ (Pa s/m): the tangential traction per unit slip velocity of a law whose viscous
/// part is `viscous` (mu_b / h_slip), at normal stress sigma_n and slip speed u.
[[nodiscard]] inline real slip_coefficient(real viscous, real normal_stress, real tan_phi,
                                           real N_slip, real u) {
    return viscous + normal_stress * tan_phi * friction_factor(N_slip, u);
}

} // namespace frana::model

#pragma once
// The Navier slip law with a pressure-dependent friction threshold (docs/design.md section 4,
// seed 5.18-5.39): the tangential traction a sliding surface exerts on the material slipping
// over it at velocity u_slip,
//   t = -(1/beta~) u_slip,  1/beta~ = mu_b / h_slip + sigma_n tan(phi_b) (1 - exp(-N_s |u|)) / |u|,
// with mu_b the material's apparent viscosity with its friction angle replaced by phi_b and
// sigma_n the normal stress on the surface. h_slip = 0 is no-slip (the solver holds such nodes
// at rest instead). The laws of a case are given per surface and material ([[basal]].slip,
// model::SlipLaw); this file evaluates them.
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

/// The normal stress sigma_n the friction threshold rests on: the pressure p (not below 0),
/// and at a node on the free surface (p = 0 there by the pressure's Dirichlet condition: the
/// rim of a mass, a sheet a particle or two thick) at least the weight the particles touching
/// it rest on it with, `contact_weight` (kg) times the normal gravity |g.n| over the node's
/// tributary area.
[[nodiscard]] inline real basal_normal_stress(real p, bool free_surface, real contact_weight,
                                              real normal_gravity, real area) {
    real sigma = std::max(p, 0.0);
    if (free_surface && area > 0) sigma = std::max(sigma, contact_weight * normal_gravity / area);
    return sigma;
}

/// 1/beta~ (Pa s/m): the tangential traction per unit slip velocity of a law whose viscous
/// part is `viscous` (mu_b / h_slip), at normal stress sigma_n and slip speed u.
[[nodiscard]] inline real slip_coefficient(real viscous, real normal_stress, real tan_phi,
                                           real N_slip, real u) {
    return viscous + normal_stress * tan_phi * friction_factor(N_slip, u);
}

} // namespace frana::model

#pragma once
// One entry point for the constitutive laws of a case's materials (one law per file:
// newtonian.hpp, bingham.hpp, frictional.hpp). The solver asks each node's law for the
// effective viscosity mu_e of sigma_D = 2 mu_e d at the element's strain rate and pressure.
#include <array>
#include <string>

#include "model/Material.hpp"
#include "model/bingham.hpp"
#include "model/frictional.hpp"
#include "model/newtonian.hpp"

namespace frana::model {

/// Checks a material's parameters for its law; `where` names it in messages ("material[2]").
void check_material(const Material& m, real regularisation, const std::string& where);

/// mu_e of sigma_D = 2 mu_e d for material m at strain-rate invariant d:d and pressure p.
[[nodiscard]] real effective_viscosity(const Material& m, real regularisation, real d_dot_d,
                                       real p);

/// The viscosity of an element: the mean over its moving vertices of each one's law at the
/// element's d:d and mean pressure (docs/design.md section 4). `vertex_material` holds the
/// material of each vertex, or a negative id for a fixed one (a wall or basal node); 0 for an
/// element with no moving vertex.
[[nodiscard]] inline real element_viscosity(const MaterialTable& materials,
                                            const std::array<index_t, 4>& vertex_material,
                                            real regularisation, real d_dot_d, real p) {
    real sum = 0;
    int moving = 0;
    for (index_t m : vertex_material)
        if (m >= 0) {
            sum += effective_viscosity(materials[m], regularisation, d_dot_d, p);
            ++moving;
        }
    return moving > 0 ? sum / moving : 0.0;
}

} // namespace frana::model

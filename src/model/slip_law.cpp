#include "model/slip_law.hpp"

#include <numbers>

#include "model/rheology.hpp"

namespace frana::model {

std::vector<std::vector<BasalSlip>> basal_slip_table(const std::vector<SlidingSurface>& surfaces,
                                                     const MaterialTable& materials) {
    std::vector<std::vector<BasalSlip>> table(surfaces.size());
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
        table[s].resize(static_cast<std::size_t>(materials.size()));
        for (const SlipLaw& law : surfaces[s].slip) {
            BasalSlip& e = table[s][law.material];
            e.defined = true;
            e.h_slip = law.h_slip;
            e.tan_phi = std::tan(law.friction_angle * std::numbers::pi / 180.0);
            e.basal_material = materials[law.material];
            e.basal_material.friction_angle = law.friction_angle;
        }
    }
    return table;
}

real viscous_slip(const BasalSlip& law, real regularisation, real d_dot_d, real p) {
    return effective_viscosity(law.basal_material, regularisation, d_dot_d, p) / law.h_slip;
}

} // namespace frana::model

#include "sim/volume_relaxation.hpp"

#include <cstddef>

#include "mesh/add_remove.hpp"
#include "mesh/boundary.hpp"

namespace frana::sim {

std::vector<real> volume_relaxation_rates(const mesh::TetMesh& mesh,
                                          const model::ParticleCloud& cloud, index_t materials,
                                          const std::vector<real>& volume_start,
                                          const std::vector<real>& outflow, real relaxation,
                                          real dt) {
    const auto volumes = mesh::kept_volume_by_material(mesh, cloud, materials);
    std::vector<real> reference = volume_start;
    for (std::size_t k = 0; k < reference.size() && k < outflow.size(); ++k)
        reference[k] -= outflow[k];
    const auto missing = mesh::missing_volume(cloud, volumes, reference);
    std::vector<real> rate(missing.size(), 0.0);
    for (std::size_t k = 0; k < rate.size(); ++k)
        if (missing[k].per_node > 0) rate[k] = missing[k].missing / (volumes[k] * relaxation * dt);
    return rate;
}

} // namespace frana::sim

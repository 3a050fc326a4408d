#pragma once
// A case's state before its first step: the seeded particles, the solids, the first mesh.
#include <vector>

#include "mesh/Mesher.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"

namespace frana::sim {

struct InitialState {
    model::CaseSpec spec;
    model::ParticleCloud cloud;
    model::Solids solids;
    mesh::Mesher mesher;
    double seeding_seconds = 0;
};

/// Seeds the particles of a loaded case ([[block]]s, walls, sliding surfaces) and tessellates
/// them once. A [gis] case is prepared by the GIS pipeline instead (app/gis_commands).
InitialState build_initial_state(model::CaseSpec spec, int threads);

/// Loads the case, then as above.
InitialState build_initial_state(const std::filesystem::path& case_file, int threads);

/// Geometric volume of each material's blocks (before clipping), by material id.
std::vector<real> block_volume_by_material(const model::CaseSpec& spec);

} // namespace frana::sim

#pragma once
// The initial particles of a case: wall nodes sampled from the walls, basal nodes from the
// sliding surfaces, then each block filled with particles at spacing h. Order and clipping
// (docs/design.md section 5):
// 1. box and plane walls;
// 2. each [[basal]] surface (flag basal, boundary id = its 0-based index in CaseSpec::basal,
//    with normal and tributary area), without the nodes inside a wall's solid, below an earlier
//    surface or within seeding_clearance * h of a node already placed (two surfaces meeting);
// 3. mesh walls, without the nodes inside another wall's solid, below a surface or within the
//    clearance of a node already placed;
// 4. blocks: no particle inside a wall or below a surface, none within the clearance of an
//    existing node (the wall and basal nodes serve there), and none inside an earlier block.
// The [gis] sliding surface (GisSurface) has no geometry here and is left out; `frana prepare`
// builds its nodes.
#include <string>

#include "core/memory_budget.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::model {

/// Fraction of h within which a new block particle is dropped because a node is already there.
inline constexpr real seeding_clearance = 0.5;

/// Builds the cloud; throws InputError naming block[i] when a block ends up with no particle.
/// Before any node is made it checks the case against the memory budget (core/memory_budget.hpp)
/// and throws InputError naming the spacing's key when it would not fit.
ParticleCloud seed_particles(const CaseSpec& spec);

/// What the case's geometry asks of the spacing: the area of its walls and sliding surfaces and
/// the volume of its blocks, as declared (before clipping). The [gis] surface is left out.
NodeDemand node_demand(const CaseSpec& spec);

/// Where the case's spacing was set, for messages: "resolution.NAME.spacing", "gis.spacing" or
/// "numerics.spacing".
std::string spacing_key(const CaseSpec& spec);

/// The solids of a case: its walls and its sliding surfaces (in the order of CaseSpec::basal,
/// GisSurface ones left out), with the geometric tolerance the mesher uses.
Solids case_solids(const CaseSpec& spec);

/// Lattice points of one block before clipping, with nodal volumes (exposed for tests).
struct BlockPoints {
    std::vector<Vec3> position;
    std::vector<real> volume;
};
BlockPoints block_points(const Block& block, real h);

} // namespace frana::model

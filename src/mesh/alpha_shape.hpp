#pragma once
// The alpha shape of the seed (thesis eq. 4.61): which Delaunay tets form the fluid domain.
// Each criterion is a small pure function; classify_tets applies them in order.
#include <array>
#include <span>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "mesh/advected_domain.hpp"
#include "model/Wall.hpp"
#include "model/flags.hpp"

namespace frana::mesh {

struct AlphaShapeParams {
    /// Keep a tet only if its circumradius R_e <= alpha * h (seed 4.61); alpha > 1.
    real alpha = 1.4;
    /// Drop a tet whose volume is below this fraction of the mean volume of the tets that pass
    /// the other criteria: such slivers carry no volume and wreck the conditioning.
    real sliver_fraction = 1e-3;
    /// Drop the contact-line wedges after the free surface is known (boundary.hpp).
    bool drop_contact_wedges = true;
    /// A tet that fails the alpha test but whose centroid lies inside the last step's domain
    /// advected to now (advected_domain.hpp) is kept while R_e <= advected_alpha h; 0 = off.
    real advected_alpha = 0;
    /// A tet that fails the alpha test but whose six edges were all edges of the last step's
    /// kept mesh, the wall and basal nodes taken as one body (AdvectedDomain::has_all_contacts),
    /// is kept while R_e <= memory_alpha h: the flow stretched it, it did not join anything
    /// new. The cap lets a body tear. 0 = off.
    real memory_alpha = 0;
    /// Drop a new tet (one with an edge the last mesh did not have) whose four nodes are all
    /// moving free-surface or isolated nodes and whose velocities pull it apart
    /// (splash_velocities): a splash bridging air, which would gain volume now and lose it
    /// when it tears again.
    bool drop_splash = false;
    /// Whether the alpha test consults the last step's mesh (Mesher::remember_domain).
    [[nodiscard]] bool uses_last_mesh() const {
        return advected_alpha > 0 || memory_alpha > 0 || drop_splash;
    }
};

/// Velocity coherence below which four free-surface nodes count as flying apart: the cosine of
/// the angle between two nodal velocities, and the ratio of two nodal speeds.
inline constexpr real splash_cosine = 0.85;
inline constexpr real splash_speed_ratio = 2.5;

/// True if the velocities va..vd of the vertices of tet (a, b, c, d) open it (its volume
/// grows) and are incoherent: two of them more than acos(splash_cosine) apart, or one speed
/// more than splash_speed_ratio times another. A sheet or a jet moving as one body has coherent
/// velocities; particles thrown apart by an impact do not.
[[nodiscard]] bool splash_velocities(const std::array<Vec3, 4>& x, const std::array<Vec3, 4>& v);

/// Alpha criterion: R_e > alpha h drops the tet.
[[nodiscard]] inline bool too_large(real circumradius, real alpha, real h) {
    return circumradius > alpha * h;
}

/// Length scale h: the mean over the tessellated nodes of their shortest Delaunay edge.
/// `shortest` is scratch space (resized to the cloud size).
[[nodiscard]] real mean_shortest_edge(std::span<const Vec3> x, const TetMesh& mesh,
                                      std::vector<real>& shortest);

/// Sets mesh.h, mesh.status and mesh.kept. Criteria, in order: a tet made only of fixed
/// (wall/basal) nodes; R_e > alpha h, unless the last mesh `advected` (may be null or empty)
/// had all its edges and R_e <= memory_alpha h, or holds its centroid and
/// R_e <= advected_alpha h; a splash (drop_splash; needs the nodes' velocities `v` and the
/// last mesh); centroid inside a solid; sliver. `flags` are the nodes' states from the last
/// remesh. Parallel over tets.
void classify_tets(std::span<const Vec3> x, std::span<const model::Flags> flags,
                   const model::Solids& solids, const AlphaShapeParams& params, TetMesh& mesh,
                   std::vector<real>& scratch, const AdvectedDomain* advected = nullptr,
                   std::span<const Vec3> v = {});

} // namespace frana::mesh

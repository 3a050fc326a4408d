#pragma once
// The remeshing stage of a PFEM step (docs/design.md section 3, steps 1-2): tessellate the nodes
// inside the tessellation box, apply the alpha shape, find the boundary and set every node's
// state. Holds its buffers from step to step.
#include <span>
#include <vector>

#include "mesh/TetMesh.hpp"
#include "mesh/alpha_shape.hpp"
#include "mesh/delaunay.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"

namespace frana::mesh {

struct MesherParams {
    AlphaShapeParams alpha_shape;
    real spacing = 0;             ///< the case's node spacing h, m
    real tessellation_margin = 3; ///< in h: fixed nodes farther than about this from every
                                  ///< moving node are left out of the tessellation (seed 7.1)
    int threads = 1;
    /// Keep the tets' qualities at each remesh so that distortion() can be measured; only
    /// needed when the remesh is triggered by distortion (remesh_beta > 0).
    bool track_distortion = false;
};

/// The mesher's parameters from a case's [numerics].
[[nodiscard]] MesherParams mesher_params(const model::NumericsSpec& numerics, int threads);

/// Seconds spent in the last remesh, by stage.
struct MesherTimings {
    double select = 0;
    double tessellation = 0;
    double alpha_shape = 0;
    double boundary = 0;
    [[nodiscard]] double total() const { return select + tessellation + alpha_shape + boundary; }
};

class Mesher {
public:
    explicit Mesher(MesherParams params) : params_(params) {}

    /// Rebuilds the mesh of the cloud; sets the mesh-state flags and nodal volumes.
    const TetMesh& remesh(model::ParticleCloud& cloud, const model::Solids& solids);

    /// Keeps the current mesh on the positions x (the nodes after the step's move) as the
    /// domain the next remesh's alpha test consults (advected_domain.hpp); a no-op unless
    /// the alpha test uses it (AlphaShapeParams::uses_last_mesh).
    void remember_domain(std::span<const Vec3> x);
    /// Follows the remembered domain through add/remove (AdvectedDomain::renumber).
    void follow_domain(std::span<const index_t> new_index, index_t size);
    /// The remembered domain (empty when off, and before the first step).
    [[nodiscard]] const AdvectedDomain& advected_domain() const { return advected_; }
    /// Restores a remembered domain (a checkpoint's); see AdvectedDomain::restore.
    void restore_domain(AdvectedDomainData data) { advected_.restore(std::move(data)); }

    /// Distortion beta (quality.hpp) of the current mesh at the cloud's current positions;
    /// +infinity (remesh) when the mesher does not track distortion.
    [[nodiscard]] real distortion(const model::ParticleCloud& cloud) const;

    [[nodiscard]] const TetMesh& mesh() const { return mesh_; }
    [[nodiscard]] const MesherTimings& timings() const { return timings_; }
    [[nodiscard]] const MesherParams& params() const { return params_; }

    /// Indices of the nodes the tessellation takes: all moving nodes, and the fixed nodes
    /// near them (all within the margin, none beyond 2 sqrt(3) margins), in index order.
    [[nodiscard]] std::vector<index_t> tessellation_nodes(const model::ParticleCloud& cloud) const;

private:
    MesherParams params_;
    Tessellator tessellator_;
    TetMesh mesh_;
    AdvectedDomain advected_;
    std::vector<real> scratch_;
    std::vector<real> reference_quality_;
    MesherTimings timings_;
};

} // namespace frana::mesh

#include "mesh/Mesher.hpp"

#include <limits>

#include <Eigen/Geometry>

#include "core/Stopwatch.hpp"
#include "mesh/boundary.hpp"
#include "mesh/quality.hpp"

namespace frana::mesh {

MesherParams mesher_params(const model::NumericsSpec& numerics, int threads) {
    MesherParams p;
    p.alpha_shape.alpha = numerics.alpha;
    p.alpha_shape.sliver_fraction = numerics.sliver_fraction;
    p.spacing = numerics.spacing;
    p.tessellation_margin = numerics.tessellation_margin;
    p.threads = threads;
    p.track_distortion = numerics.remesh_beta > 0;
    return p;
}

std::vector<index_t> Mesher::tessellation_nodes(const model::ParticleCloud& cloud) const {
    const auto x = cloud.position();
    Eigen::AlignedBox<real, 3> box;
    for (index_t i = 0; i < cloud.size(); ++i)
        if (!cloud.is_fixed(i)) box.extend(x[i]);
    std::vector<index_t> ids;
    ids.reserve(static_cast<std::size_t>(cloud.size()));
    if (box.isEmpty()) {
        for (index_t i = 0; i < cloud.size(); ++i) ids.push_back(i);
        return ids;
    }
    const Vec3 margin = Vec3::Constant(params_.tessellation_margin * params_.spacing);
    const Eigen::AlignedBox<real, 3> grown(box.min() - margin, box.max() + margin);
    for (index_t i = 0; i < cloud.size(); ++i)
        if (!cloud.is_fixed(i) || grown.contains(x[i])) ids.push_back(i);
    return ids;
}

const TetMesh& Mesher::remesh(model::ParticleCloud& cloud, const model::Solids& solids) {
    Stopwatch clock;
    const std::vector<index_t> ids = tessellation_nodes(cloud);
    timings_.select = clock.seconds();

    clock.restart();
    tessellator_.tessellate(cloud.position(), ids, params_.threads, mesh_);
    timings_.tessellation = clock.seconds();

    clock.restart();
    classify_tets(cloud.position(), cloud.flags(), solids, params_.alpha_shape, mesh_, scratch_);
    timings_.alpha_shape = clock.seconds();

    clock.restart();
    find_boundary_faces(mesh_, cloud.flags());
    update_node_state(mesh_, cloud);
    if (params_.alpha_shape.drop_contact_wedges &&
        drop_contact_wedges(mesh_, cloud.position(), cloud.flags(), 0.5 * mesh_.h) > 0) {
        find_boundary_faces(mesh_, cloud.flags());
        update_node_state(mesh_, cloud);
    }
    if (params_.track_distortion) reference_quality_ = kept_quality(mesh_, cloud.position());
    timings_.boundary = clock.seconds();
    return mesh_;
}

real Mesher::distortion(const model::ParticleCloud& cloud) const {
    if (!params_.track_distortion) return std::numeric_limits<real>::infinity();
    return mesh::distortion(mesh_, cloud.position(), reference_quality_);
}

} // namespace frana::mesh

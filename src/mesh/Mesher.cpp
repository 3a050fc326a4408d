#include "mesh/Mesher.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include <Eigen/Geometry>

#include "core/Stopwatch.hpp"
#include "mesh/boundary.hpp"
#include "mesh/quality.hpp"

namespace frana::mesh {

MesherParams mesher_params(const model::NumericsSpec& numerics, int threads) {
    MesherParams p;
    p.alpha_shape.alpha = numerics.alpha;
    p.alpha_shape.sliver_fraction = numerics.sliver_fraction;
    p.alpha_shape.advected_alpha = numerics.advected_alpha;
    p.alpha_shape.memory_alpha = numerics.memory_alpha;
    p.alpha_shape.drop_splash = numerics.drop_splash;
    p.spacing = numerics.spacing;
    p.tessellation_margin = numerics.tessellation_margin;
    p.threads = threads;
    p.track_distortion = numerics.remesh_beta > 0;
    return p;
}

std::vector<index_t> Mesher::tessellation_nodes(const model::ParticleCloud& cloud) const {
    // Cells of the margin's size; a fixed node is taken if it lies in the moving nodes'
    // bounding box grown by the margin and its cell or one of the 26 around it holds a moving
    // node, so every fixed node within the margin of a moving node is (and none beyond
    // 2 sqrt(3) margins). A kept tet with a moving vertex has a circumsphere of radius
    // < alpha h that the full point set leaves empty: with a margin above 2 alpha h all points
    // of that sphere are taken, so the kept tets are those of the tessellation of every node.
    const auto x = cloud.position();
    const real cell = params_.tessellation_margin * params_.spacing;
    using Cell = std::array<std::int64_t, 3>;
    const auto cell_of = [cell](const Vec3& p) {
        return Cell{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                    static_cast<std::int64_t>(std::floor(p.y() / cell)),
                    static_cast<std::int64_t>(std::floor(p.z() / cell))};
    };
    const auto key = [](const Cell& c) {
        constexpr std::uint64_t mask = (1ULL << 21) - 1; // 2 million cells each way
        return (static_cast<std::uint64_t>(c[0]) & mask) |
               ((static_cast<std::uint64_t>(c[1]) & mask) << 21) |
               ((static_cast<std::uint64_t>(c[2]) & mask) << 42);
    };
    std::unordered_set<std::uint64_t> occupied;
    Eigen::AlignedBox<real, 3> box;
    for (index_t i = 0; i < cloud.size(); ++i)
        if (!cloud.is_fixed(i)) {
            occupied.insert(key(cell_of(x[i])));
            box.extend(x[i]);
        }
    std::vector<index_t> ids;
    ids.reserve(static_cast<std::size_t>(cloud.size()));
    if (occupied.empty() || !(cell > 0)) {
        for (index_t i = 0; i < cloud.size(); ++i) ids.push_back(i);
        return ids;
    }
    const Vec3 margin = Vec3::Constant(cell);
    const Eigen::AlignedBox<real, 3> grown(box.min() - margin, box.max() + margin);
    const auto near_moving = [&](const Vec3& p) {
        if (!grown.contains(p)) return false;
        const Cell c = cell_of(p);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (occupied.contains(key({c[0] + dx, c[1] + dy, c[2] + dz}))) return true;
        return false;
    };
    for (index_t i = 0; i < cloud.size(); ++i)
        if (!cloud.is_fixed(i) || near_moving(x[i])) ids.push_back(i);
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
    if (params_.alpha_shape.memory_alpha > 0 && !advected_.empty())
        advected_.find_contacts(cloud.flags());
    classify_tets(cloud.position(), cloud.flags(), solids, params_.alpha_shape, mesh_, scratch_,
                  &advected_, cloud.velocity());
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

void Mesher::remember_domain(std::span<const Vec3> x) {
    if (params_.alpha_shape.uses_last_mesh()) advected_.capture(mesh_, x);
}

void Mesher::follow_domain(std::span<const index_t> new_index, index_t size) {
    advected_.renumber(new_index, size);
}

real Mesher::distortion(const model::ParticleCloud& cloud) const {
    if (!params_.track_distortion) return std::numeric_limits<real>::infinity();
    return mesh::distortion(mesh_, cloud.position(), reference_quality_);
}

} // namespace frana::mesh

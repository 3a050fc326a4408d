// The only translation unit that includes CGAL.
#include "mesh/delaunay.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/Stopwatch.hpp"
#include "core/error.hpp"
#include "mesh/insertion_choice.hpp"

namespace frana::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<index_t, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<index_t, K,
                                                     CGAL::Delaunay_triangulation_cell_base_3<K>>;
using SequentialTds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Sequential_tag>;
using ParallelTds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>;
using SequentialDelaunay = CGAL::Delaunay_triangulation_3<K, SequentialTds>;
using ParallelDelaunay =
    CGAL::Delaunay_triangulation_3<K, ParallelTds, CGAL::Default,
                                   CGAL::Spatial_lock_grid_3<CGAL::Tag_priority_blocking>>;

/// Cells of the lock grid per axis for parallel insertion (CGAL's examples use 50).
constexpr int lock_grid_cells = 50;

void check_input(std::span<const Vec3> points, std::span<const index_t> ids) {
    if (ids.size() < 4)
        throw InputError(
            fmt::format("tessellation: {} particle(s) to tessellate; a 3D domain needs at least 4",
                        ids.size()));
    for (index_t id : ids)
        if (!points[id].allFinite())
            throw InputError(fmt::format("tessellation: particle {} has a non-finite position "
                                         "({}, {}, {})",
                                         id, points[id].x(), points[id].y(), points[id].z()));
}

/// Copies the finite cells of `dt` into the mesh; throws on duplicates or a flat point set.
template <typename DT>
void extract(DT& dt, std::span<const Vec3> points, std::span<const index_t> ids, TetMesh& mesh) {
    if (dt.dimension() < 3)
        throw InputError(fmt::format("tessellation: the {} particles are all coplanar (or "
                                     "collinear); a 3D domain needs volume",
                                     ids.size()));
    if (dt.number_of_vertices() != ids.size()) {
        // CGAL keeps one vertex per position: find a particle that has no vertex of its own.
        std::vector<char> has_vertex(points.size(), 0);
        for (auto v : dt.finite_vertex_handles()) has_vertex[v->info()] = 1;
        for (index_t id : ids)
            if (!has_vertex[id]) {
                const auto v = dt.nearest_vertex(
                    typename K::Point_3(points[id].x(), points[id].y(), points[id].z()));
                throw InputError(fmt::format(
                    "tessellation: particles {} and {} coincide at ({}, {}, {}); every particle "
                    "needs a position of its own",
                    v->info(), id, points[id].x(), points[id].y(), points[id].z()));
            }
    }
    index_t n = 0;
    for (auto c : dt.all_cell_handles()) c->info() = dt.is_infinite(c) ? invalid_index : n++;
    mesh.tets.resize(static_cast<std::size_t>(n));
    mesh.neighbours.resize(static_cast<std::size_t>(n));
    for (auto c : dt.finite_cell_handles()) {
        const auto e = static_cast<std::size_t>(c->info());
        for (int i = 0; i < 4; ++i) {
            mesh.tets[e][i] = c->vertex(i)->info();
            mesh.neighbours[e][i] = c->neighbor(i)->info();
        }
    }
}

std::vector<std::pair<K::Point_3, index_t>> to_cgal(std::span<const Vec3> points,
                                                    std::span<const index_t> ids) {
    std::vector<std::pair<K::Point_3, index_t>> out;
    out.reserve(ids.size());
    for (index_t id : ids)
        out.emplace_back(K::Point_3(points[id].x(), points[id].y(), points[id].z()), id);
    return out;
}

/// Buffers of canonical_order, kept from step to step (no new pages once large enough).
struct Renumbering {
    /// A tet in its bucket (that of its lowest vertex): its other three vertices, in the
    /// tet's order, and its index before the renumbering.
    struct Entry {
        std::array<index_t, 3> rest;
        index_t tet;
        [[nodiscard]] std::array<index_t, 3> key() const {
            return {rest[0], std::min(rest[1], rest[2]), std::max(rest[1], rest[2])};
        }
    };
    std::vector<Entry> entries;
    std::vector<Tet> tets;
    std::vector<std::array<index_t, 4>> neighbours;
    std::vector<index_t> bucket_end, rank;
};

/// CGAL's parallel insertion yields the same tets in every run (the Delaunay tessellation of a
/// point set is unique: CGAL's symbolic perturbation settles the cospherical cases whatever the
/// insertion order), but in an order of its own each time, and every sum over the tets then
/// rounds differently: two runs of one case on two threads parted in the 16th digit of the
/// kept volume before the first step. This puts the tets in an order that depends on the
/// tessellation only: each tet's vertices from the lowest particle index up (the last two
/// swapped if that takes an odd permutation, so that the orientation stays), and the tets by
/// their sorted vertices. A counting sort on the lowest vertex and a sort of each such bucket
/// (about six tets) keep it linear: ~0.2 us per node on two threads (bench_step).
void canonical_order(TetMesh& mesh, std::size_t points, Renumbering& r) {
    const std::size_t n = mesh.tets.size();
    // Each tet's vertices (and the neighbours opposite them) in canonical order, in place.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& range) {
        for (std::size_t e = range.begin(); e != range.end(); ++e) {
            const Tet t = mesh.tets[e];
            const std::array<index_t, 4> across = mesh.neighbours[e];
            std::array<int, 4> p{0, 1, 2, 3};
            bool odd = false;
            for (int i = 1; i < 4; ++i) // insertion sort of the four positions by particle
                for (int j = i; j > 0 && t[p[j - 1]] > t[p[j]]; --j) {
                    std::swap(p[j - 1], p[j]);
                    odd = !odd;
                }
            if (odd) std::swap(p[2], p[3]);
            for (int i = 0; i < 4; ++i) {
                mesh.tets[e][i] = t[p[i]];
                mesh.neighbours[e][i] = across[p[i]];
            }
        }
    });
    // Buckets by the lowest vertex (a counting sort), then each bucket by the other three.
    r.bucket_end.assign(points, 0);
    for (const Tet& t : mesh.tets) ++r.bucket_end[t[0]];
    for (std::size_t v = 1; v < points; ++v) r.bucket_end[v] += r.bucket_end[v - 1];
    r.entries.resize(n);
    for (std::size_t e = n; e-- > 0;) { // filling each bucket from its end
        const Tet& t = mesh.tets[e];
        r.entries[--r.bucket_end[t[0]]] = {{t[1], t[2], t[3]}, static_cast<index_t>(e)};
    }
    // bucket_end[v] is now the start of bucket v.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points), [&](const auto& range) {
        for (std::size_t v = range.begin(); v != range.end(); ++v) {
            const auto first = r.entries.begin() + r.bucket_end[v];
            const auto last =
                v + 1 < points ? r.entries.begin() + r.bucket_end[v + 1] : r.entries.end();
            std::sort(first, last, [](const Renumbering::Entry& a, const Renumbering::Entry& b) {
                return a.key() < b.key();
            });
        }
    });
    r.rank.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k)
            r.rank[r.entries[k].tet] = static_cast<index_t>(k);
    });
    r.tets.resize(n);
    r.neighbours.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
            const index_t e = r.entries[k].tet;
            r.tets[k] = mesh.tets[e];
            for (int i = 0; i < 4; ++i) {
                const index_t f = mesh.neighbours[e][i];
                r.neighbours[k][i] = f == invalid_index ? invalid_index : r.rank[f];
            }
        }
    });
    std::swap(mesh.tets, r.tets);
    std::swap(mesh.neighbours, r.neighbours);
}

} // namespace

struct Tessellator::Impl {
    std::unique_ptr<SequentialDelaunay> sequential;
    std::unique_ptr<ParallelDelaunay> parallel;
    std::unique_ptr<ParallelDelaunay::Lock_data_structure> locks;
    Renumbering renumbering;
    InsertionChoice choice;
};

Tessellator::Tessellator() : impl_(std::make_unique<Impl>()) {}
Tessellator::~Tessellator() = default;
Tessellator::Tessellator(Tessellator&&) noexcept = default;
Tessellator& Tessellator::operator=(Tessellator&&) noexcept = default;

void Tessellator::tessellate(std::span<const Vec3> points, std::span<const index_t> ids,
                             int threads, TetMesh& mesh) {
    check_input(points, ids);
    auto input = to_cgal(points, ids);
    mesh.tessellated_nodes = static_cast<index_t>(ids.size());
    const bool parallel = threads > 1 && impl_->choice.parallel();
    Stopwatch clock;
    if (!parallel) {
        if (!impl_->sequential) impl_->sequential = std::make_unique<SequentialDelaunay>();
        impl_->sequential->clear();
        // Range insertion sorts the points along a Hilbert curve first.
        impl_->sequential->insert(input.begin(), input.end());
        extract(*impl_->sequential, points, ids, mesh);
        if (threads > 1) impl_->choice.record(false, clock.seconds(), ids.size());
        canonical_order(mesh, points.size(), impl_->renumbering);
        return;
    }
    Eigen::AlignedBox<real, 3> box;
    for (index_t id : ids) box.extend(points[id]);
    const Vec3 pad = Vec3::Constant(1e-6 * (box.diagonal().norm() + 1.0));
    const CGAL::Bbox_3 bbox(box.min().x() - pad.x(), box.min().y() - pad.y(),
                            box.min().z() - pad.z(), box.max().x() + pad.x(),
                            box.max().y() + pad.y(), box.max().z() + pad.z());
    impl_->locks = std::make_unique<ParallelDelaunay::Lock_data_structure>(bbox, lock_grid_cells);
    impl_->parallel = std::make_unique<ParallelDelaunay>(K(), impl_->locks.get());
    impl_->parallel->insert(input.begin(), input.end());
    extract(*impl_->parallel, points, ids, mesh);
    impl_->choice.record(true, clock.seconds(), ids.size());
    canonical_order(mesh, points.size(), impl_->renumbering);
}

long Tessellator::sequential_insertions() const {
    return impl_->choice.sequential_calls();
}

} // namespace frana::mesh

#pragma once
// 3D Delaunay tessellation of a set of particles (CGAL, in delaunay.cpp only).
#include <memory>
#include <span>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"

namespace frana::mesh {

/// Builds the Delaunay tessellation of points[ids] and writes its finite tets (as particle
/// indices, positively oriented) and their face neighbours into mesh.tets / mesh.neighbours.
/// The triangulation is kept between calls so its memory is reused from step to step.
/// Parallel (TBB) when threads > 1, unless the sequential insertion has lately been the faster
/// one on this machine (another process on the cores): both give the same tets. Throws InputError
/// if fewer than 4 points are given, a coordinate is not finite, two particles coincide, or all
/// points are coplanar.
class Tessellator {
public:
    Tessellator();
    ~Tessellator();
    Tessellator(const Tessellator&) = delete;
    Tessellator& operator=(const Tessellator&) = delete;
    Tessellator(Tessellator&&) noexcept;
    Tessellator& operator=(Tessellator&&) noexcept;

    void tessellate(std::span<const Vec3> points, std::span<const index_t> ids, int threads,
                    TetMesh& mesh);

    /// Calls with threads > 1 that took the sequential insertion (its probes included).
    [[nodiscard]] long sequential_insertions() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace frana::mesh

#pragma once
// Sliding surfaces ([[basal]], docs/design.md sections 4 and 5): the terrain a landslide slides on.
// A surface is sampled as basal nodes at the node spacing; they are Eulerian (they never move),
// become active only while a kept tet uses them, and carry the Navier slip law with a
// pressure-dependent friction threshold of the material that slides over them. The region
// below a surface is solid: no kept tet has its centroid there and no particle ends there.
//
// Three geometries, one interface: a finite plane, a triangulated surface (STL/OBJ) and a height
// field on a regular grid (what the GIS pipeline builds from a DEM).
#include <filesystem>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "core/types.hpp"
#include "model/HeightField.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"

namespace frana::model {

/// The slip law of one material on a sliding surface (docs/design.md section 4, seed 5.18
/// and 5.26): traction t = -(1/beta~) u_slip with
///   1/beta~ = mu_b / h_slip + p+ tan(phi_b) (1 - exp(-N_slip |u_slip|)) / |u_slip|,
/// mu_b the material's apparent viscosity with its friction angle replaced by phi_b.
/// h_slip = 0 is no-slip.
struct SlipLaw {
    index_t material = invalid_index;
    real h_slip = 0;         ///< slip length, m, >= 0
    real friction_angle = 0; ///< basal friction angle phi_b, degrees, in [0, 90)
};

/// A height field z(x, y) as a sliding surface; the solid is below it, over its grid.
struct HeightFieldSurface {
    std::shared_ptr<const HeightField> field;
    std::filesystem::path file; ///< where it was read from (empty if built in memory)
};

/// The sliding surface that a [gis] section builds (the DEM outside the releases, the rupture
/// surface under them). It has no geometry until the case is prepared, which replaces it by a
/// HeightFieldSurface.
struct GisSurface {};

struct SlidingSurface {
    /// PlaneWall: the solid is the half-space behind the plane over its extent (as a wall's);
    /// MeshWall: the region behind the surface within its footprint (TriangleSurface.hpp).
    std::variant<GisSurface, PlaneWall, MeshWall, HeightFieldSurface> geometry;
    std::string name; ///< "basal[1]", for messages
    /// One law per material that may slide on the surface, in the order of the case file.
    std::vector<SlipLaw> slip;

    /// The law of `material`, or nullptr if the case gives none.
    [[nodiscard]] const SlipLaw* law(index_t material) const {
        for (const SlipLaw& s : slip)
            if (s.material == material) return &s;
        return nullptr;
    }
};

/// True if p lies below (behind) the surface by more than `tol`, within its extent.
[[nodiscard]] bool below(const SlidingSurface& surface, const Vec3& p, real tol);

/// If p lies below the surface, puts it back `inset` above it (along the surface normal there)
/// and cancels the velocity component into the surface. Returns true if p was moved.
bool push_out(const SlidingSurface& surface, Vec3& p, Vec3& v, real inset);

/// Appends the surface's basal nodes at spacing close to h, flagged `basal`, with boundary id
/// `surface_id`, the area-weighted unit normal of the surface triangulation around each node
/// (pointing to the flow) and its tributary area (NodeInit::area: the surface area closer to it
/// than to any other of the surface's nodes). Returns the number of nodes added.
index_t sample_sliding_surface(const SlidingSurface& surface, real h, index_t surface_id,
                               ParticleCloud& cloud);

} // namespace frana::model

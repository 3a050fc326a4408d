#include "mesh/boundary.hpp"

#include "mesh/tet_geometry.hpp"

namespace frana::mesh {

void find_boundary_faces(TetMesh& mesh, std::span<const model::Flags> flags) {
    // What lies across a face: the domain itself, air, or a solid.
    constexpr char inside = 0, air = 1, solid = 2;
    const std::size_t n = mesh.tets.size();
    std::vector<char> side(n, inside);
    std::vector<index_t> slivers;
    for (std::size_t e = 0; e < n; ++e) {
        switch (mesh.status[e]) {
        case TetStatus::kept:
            break;
        case TetStatus::sliver:
            slivers.push_back(static_cast<index_t>(e));
            break;
        case TetStatus::too_large:
        case TetStatus::contact_wedge:
        case TetStatus::splash:
            side[e] = air;
            break;
        case TetStatus::fixed_only:
        case TetStatus::in_solid:
            side[e] = solid;
            break;
        }
    }
    // Slivers take the side of their neighbours, air first; repeat until nothing changes.
    for (bool changed = true; changed;) {
        changed = false;
        for (index_t e : slivers) {
            if (side[e] == air) continue;
            char best = side[e];
            for (index_t nb : mesh.neighbours[e]) {
                const char s = nb == invalid_index ? air : side[nb];
                if (s == air)
                    best = air;
                else if (s == solid && best == inside)
                    best = solid;
            }
            if (best != side[e]) {
                side[e] = best;
                changed = true;
            }
        }
    }
    mesh.boundary_faces.clear();
    mesh.free_surface_face.clear();
    mesh.boundary_face_element.clear();
    for (std::size_t k = 0; k < mesh.kept.size(); ++k) {
        const index_t e = mesh.kept[k];
        const Tet& t = mesh.tets[e];
        for (int i = 0; i < 4; ++i) {
            const index_t nb = mesh.neighbours[e][i];
            const char s = nb == invalid_index ? air : side[nb];
            if (s == inside) continue;
            const auto& f = outward_face[i];
            const Tri face{t[f[0]], t[f[1]], t[f[2]]};
            const bool moving = !model::is_fixed(flags[face[0]]) ||
                                !model::is_fixed(flags[face[1]]) ||
                                !model::is_fixed(flags[face[2]]);
            mesh.boundary_faces.push_back(face);
            mesh.free_surface_face.push_back(s == air && moving ? 1 : 0);
            mesh.boundary_face_element.push_back(static_cast<index_t>(k));
        }
    }
}

void update_node_state(const TetMesh& mesh, model::ParticleCloud& cloud) {
    auto flags = cloud.flags();
    auto volume = cloud.volume();
    const auto x = cloud.position();
    // A particle that leaves the mesh keeps the volume it had there while it flies.
    std::vector<real> carried(volume.begin(), volume.end());
    for (index_t i = 0; i < cloud.size(); ++i) {
        flags[i] = static_cast<model::Flags>(flags[i] & ~model::mesh_state_flags);
        volume[i] = 0;
    }
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        const real quarter = 0.25 * signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
        for (index_t v : t) {
            flags[v] |= model::NodeFlag::active;
            volume[v] += quarter;
        }
    }
    for (std::size_t k = 0; k < mesh.boundary_faces.size(); ++k) {
        if (!mesh.free_surface_face[k]) continue;
        for (index_t v : mesh.boundary_faces[k]) flags[v] |= model::NodeFlag::free_surface;
    }
    for (index_t i = 0; i < cloud.size(); ++i)
        if (!model::is_fixed(flags[i]) && !model::has(flags[i], model::NodeFlag::active)) {
            flags[i] |= model::NodeFlag::isolated;
            volume[i] = carried[static_cast<std::size_t>(i)];
        }
}

index_t drop_contact_wedges(TetMesh& mesh, std::span<const Vec3> x,
                            std::span<const model::Flags> flags, real air_gap) {
    // Outward normal of the free surface at its moving nodes: the area-weighted sum over the
    // free-surface faces of moving nodes only around them (the faces that touch a wall node
    // are those of the wedges themselves and lean away from the wall); all free-surface faces
    // where a node has none of those. Unnormalised: only the direction is used.
    std::vector<Vec3> normal(x.size(), Vec3::Zero()), fallback(x.size(), Vec3::Zero());
    for (std::size_t k = 0; k < mesh.boundary_faces.size(); ++k) {
        if (!mesh.free_surface_face[k]) continue;
        const Tri& f = mesh.boundary_faces[k];
        const Vec3 n = (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
        const bool moving_only = !model::is_fixed(flags[f[0]]) && !model::is_fixed(flags[f[1]]) &&
                                 !model::is_fixed(flags[f[2]]);
        for (index_t v : f)
            if (!model::is_fixed(flags[v])) (moving_only ? normal : fallback)[v] += n;
    }
    for (std::size_t v = 0; v < x.size(); ++v)
        if (normal[v].squaredNorm() == 0) normal[v] = fallback[v];
    const auto in_air = [&](index_t fixed, index_t surface) {
        const real len = normal[surface].norm();
        return len > 0 && (x[fixed] - x[surface]).dot(normal[surface]) > air_gap * len;
    };
    std::size_t kept = 0;
    index_t dropped = 0;
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        bool has_fixed = false, surface_only = true;
        for (index_t v : t) {
            if (model::is_fixed(flags[v]))
                has_fixed = true;
            else
                surface_only = surface_only && model::has(flags[v], model::NodeFlag::free_surface);
        }
        bool wedge = false;
        if (has_fixed && surface_only)
            for (index_t w : t)
                if (model::is_fixed(flags[w]))
                    for (index_t b : t)
                        wedge = wedge || (!model::is_fixed(flags[b]) && in_air(w, b));
        if (wedge) {
            mesh.status[e] = TetStatus::contact_wedge;
            ++dropped;
        } else {
            mesh.kept[kept++] = e;
        }
    }
    mesh.kept.resize(kept);
    return dropped;
}

std::vector<real> kept_volume_by_material(const TetMesh& mesh, const model::ParticleCloud& cloud,
                                          index_t materials) {
    std::vector<real> out(static_cast<std::size_t>(materials), 0.0);
    const auto x = cloud.position();
    const auto mat = cloud.material();
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        int moving = 0;
        for (index_t v : t) moving += cloud.is_fixed(v) ? 0 : 1;
        if (moving == 0) continue;
        const real share = signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) / moving;
        for (index_t v : t)
            if (!cloud.is_fixed(v) && mat[v] >= 0 && mat[v] < materials) out[mat[v]] += share;
    }
    return out;
}

real kept_volume(const TetMesh& mesh, std::span<const Vec3> x) {
    real v = 0;
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        v += signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
    }
    return v;
}

} // namespace frana::mesh

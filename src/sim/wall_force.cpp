#include "sim/wall_force.hpp"

#include <algorithm>
#include <array>

#include "fem/tet_kernels.hpp"
#include "mesh/tet_geometry.hpp"
#include "model/rheology.hpp"

namespace frana::sim {

namespace {

/// sigma_D = 2 mu_e d of one kept tet (see wall_forces).
fem::Mat3 deviatoric_stress(const Tet& t, const model::ParticleCloud& cloud,
                            const model::MaterialTable& materials, real regularisation) {
    const auto x = cloud.position();
    const auto v = cloud.velocity();
    const auto p = cloud.pressure();
    const auto mat = cloud.material();
    const fem::TetGeometry g = fem::tet_geometry(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
    fem::ElementVector u;
    for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = v[t[a]];
    const fem::Mat3 d = fem::strain_rate(g, u);
    const real p_mean = 0.25 * (p[t[0]] + p[t[1]] + p[t[2]] + p[t[3]]);
    std::array<index_t, 4> vertex_material{};
    bool any = false;
    for (int a = 0; a < 4; ++a) {
        const index_t node = t[a];
        const bool moving = !cloud.is_fixed(node) && mat[node] >= 0 && mat[node] < materials.size();
        vertex_material[a] = moving ? mat[node] : -1;
        any = any || moving;
    }
    if (!any) return fem::Mat3::Zero(); // no material in the tet: no viscous stress
    return (2.0 * model::element_viscosity(materials, vertex_material, regularisation,
                                           d.squaredNorm(), p_mean)) *
           d;
}

/// The face's nodes in increasing order: the same key for either orientation.
Tri sorted(Tri f) {
    std::sort(f.begin(), f.end());
    return f;
}

} // namespace

std::vector<Vec3> wall_forces(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                              const model::MaterialTable& materials, index_t wall_count,
                              real regularisation_N) {
    std::vector<Vec3> force(static_cast<std::size_t>(std::max<index_t>(wall_count, 0)),
                            Vec3::Zero());
    const auto x = cloud.position();
    const auto p = cloud.pressure();
    const auto boundary = cloud.boundary();
    // The wall id of a wall node, or invalid_index.
    const auto wall_of = [&](index_t node) {
        if (!cloud.has(node, model::NodeFlag::wall)) return invalid_index;
        const index_t w = boundary[node];
        return w >= 0 && w < wall_count ? w : invalid_index;
    };
    // The domain's boundary faces made of one wall's nodes, as sorted keys. The tet loop below
    // finds the tet (for sigma_D) of each; a face of wall nodes against a dropped tet that the
    // boundary counts as inside (a sliver between kept tets) is no wall face.
    std::vector<Tri> wetted;
    for (const Tri& f : mesh.boundary_faces) {
        const index_t w = wall_of(f[0]);
        if (w != invalid_index && wall_of(f[1]) == w && wall_of(f[2]) == w)
            wetted.push_back(sorted(f));
    }
    if (wetted.empty()) return force;
    std::sort(wetted.begin(), wetted.end());
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        bool have_stress = false;
        fem::Mat3 sigma_d = fem::Mat3::Zero();
        for (int i = 0; i < 4; ++i) {
            const index_t nb = mesh.neighbours[e][i];
            if (nb != invalid_index && mesh.status[nb] == mesh::TetStatus::kept) continue;
            const auto& f = mesh::outward_face[i];
            const index_t a = t[f[0]], b = t[f[1]], c = t[f[2]];
            const index_t w = wall_of(a);
            if (w == invalid_index || wall_of(b) != w || wall_of(c) != w) continue;
            if (!std::binary_search(wetted.begin(), wetted.end(), sorted({a, b, c}))) continue;
            // Unit normal away from the opposite vertex: out of the material whatever the
            // orientation of the (possibly moved) tet.
            const Vec3 cross = (x[b] - x[a]).cross(x[c] - x[a]);
            const real norm = cross.norm();
            if (!(norm > 0)) continue; // a degenerate face carries no force
            Vec3 n = cross / norm;
            if (n.dot(x[t[i]] - x[a]) > 0) n = -n;
            if (!have_stress) {
                sigma_d = deviatoric_stress(t, cloud, materials, regularisation_N);
                have_stress = true;
            }
            const real area = 0.5 * norm;
            const real p_face = (p[a] + p[b] + p[c]) / 3.0;
            force[static_cast<std::size_t>(w)] += area * (p_face * n - sigma_d * n);
        }
    }
    return force;
}

} // namespace frana::sim

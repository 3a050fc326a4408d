#pragma once
// Basal lattices with blocks of tets over them, for the envelope tests: the meshes are built
// directly (no tessellation), so that every chord and height is known.
#include <array>
#include <functional>
#include <random>
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"
#include "sim/Envelope.hpp"

namespace frana::test {

inline real signed_volume(const std::vector<Vec3>& x, const Tet& t) {
    return (x[t[1]] - x[t[0]]).dot((x[t[2]] - x[t[0]]).cross(x[t[3]] - x[t[0]])) / 6;
}

/// Basal nodes on the (nx + 1) x (ny + 1) lattice of spacing h at z = 0, each with the plan
/// area h^2 (as if the plane went on beyond the lattice), and blocks of moving nodes over
/// cells of it, split into tets: each hexahedral cell into the 6 tets of its Kuhn
/// (Freudenthal) decomposition, which is conforming between cells.
struct Layer {
    real h = 0.125; // a power of 2: lattice coordinates are exact
    int nx, ny;
    model::ParticleCloud cloud;
    mesh::TetMesh mesh;
    std::vector<index_t> basal; // (i, j) -> cloud index
    model::MaterialTable materials;

    Layer(int nx_, int ny_, bool moving_first = false) : nx(nx_), ny(ny_) {
        materials.add({.name = "sand", .density = 1500, .viscosity = 1});
        model::Material water{.name = "water", .density = 1000, .viscosity = 1e-3};
        water.water = true;
        materials.add(water);
        if (moving_first) { // moving nodes before the basal ones, to be removed in tests
            for (int k = 0; k < 7; ++k) {
                model::NodeInit n;
                n.position = Vec3(-5.0 - k, 0, 1);
                n.material = 0;
                cloud.add(n);
            }
        }
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) {
                model::NodeInit n;
                n.position = Vec3(i * h, j * h, 0);
                n.flags = model::NodeFlag::basal;
                n.normal = Vec3(0, 0, 1);
                n.boundary = 0;
                n.area = h * h;
                basal.push_back(cloud.add(n));
            }
    }
    [[nodiscard]] index_t basal_at(int i, int j) const {
        return basal[static_cast<std::size_t>(i + (nx + 1) * j)];
    }
    [[nodiscard]] index_t row_of(int i, int j) const { return i + (nx + 1) * j; }

    /// A block over cells [i0, i1) x [j0, j1): k layers of thickness dz, the node at lattice
    /// (i, j, layer) of material material(i, j, layer). `jitter` (in h) moves the nodes inside
    /// the block in 3D and those inside its top face within the face, so that the block stays
    /// [i0 h, i1 h] x [j0 h, j1 h] x [0, k dz]. Returns the node indices [i][j][layer].
    std::vector<std::vector<std::vector<index_t>>>
    block(int i0, int i1, int j0, int j1, int k, real dz,
          const std::function<index_t(int, int, int)>& material, real jitter = 0,
          unsigned seed = 1) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<real> u(-jitter * h, jitter * h);
        std::vector<std::vector<std::vector<index_t>>> node(
            static_cast<std::size_t>(i1 - i0 + 1),
            std::vector<std::vector<index_t>>(
                static_cast<std::size_t>(j1 - j0 + 1),
                std::vector<index_t>(static_cast<std::size_t>(k + 1))));
        for (int i = i0; i <= i1; ++i)
            for (int j = j0; j <= j1; ++j)
                for (int l = 0; l <= k; ++l) {
                    auto& slot =
                        node[static_cast<std::size_t>(i - i0)][static_cast<std::size_t>(j - j0)]
                            [static_cast<std::size_t>(l)];
                    if (l == 0) {
                        slot = basal_at(i, j);
                        continue;
                    }
                    Vec3 p(i * h, j * h, l * dz);
                    const bool inside_xy = i > i0 && i < i1 && j > j0 && j < j1;
                    if (inside_xy && jitter > 0) {
                        p.x() += u(rng);
                        p.y() += u(rng);
                        if (l < k) p.z() += u(rng) * dz / h;
                    }
                    model::NodeInit n;
                    n.position = p;
                    n.material = material(i, j, l);
                    slot = cloud.add(n);
                }
        const std::array<std::array<int, 3>, 6> orders{
            {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
        std::vector<Vec3> x(cloud.position().begin(), cloud.position().end());
        for (int i = i0; i < i1; ++i)
            for (int j = j0; j < j1; ++j)
                for (int l = 0; l < k; ++l)
                    for (const auto& order : orders) {
                        std::array<int, 3> c{0, 0, 0};
                        Tet t{};
                        const auto at = [&] {
                            return node[static_cast<std::size_t>(i - i0 + c[0])]
                                       [static_cast<std::size_t>(j - j0 + c[1])]
                                       [static_cast<std::size_t>(l + c[2])];
                        };
                        t[0] = at();
                        for (int s = 0; s < 3; ++s) {
                            ++c[static_cast<std::size_t>(order[static_cast<std::size_t>(s)])];
                            t[static_cast<std::size_t>(s + 1)] = at();
                        }
                        if (signed_volume(x, t) < 0) std::swap(t[2], t[3]);
                        mesh.kept.push_back(static_cast<index_t>(mesh.tets.size()));
                        mesh.tets.push_back(t);
                        mesh.status.push_back(mesh::TetStatus::kept);
                    }
        return node;
    }

    [[nodiscard]] sim::EnvelopeOptions options() const {
        sim::EnvelopeOptions o;
        o.case_name = "layer";
        o.spacing = h;
        return o;
    }
    [[nodiscard]] std::vector<Vec3> positions() const {
        return {cloud.position().begin(), cloud.position().end()};
    }
};

} // namespace frana::test

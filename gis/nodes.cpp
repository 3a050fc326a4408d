#include "gis/nodes.hpp"

#include <cmath>
#include <memory>

#include "model/SlidingSurface.hpp"
#include "model/flags.hpp"

namespace frana::gis::pipeline {

namespace {

/// A deterministic value in [-1, 1] from a node's grid position, layer and body (splitmix64).
real jitter(std::uint64_t i, std::uint64_t j, std::uint64_t k, std::uint64_t body,
            std::uint64_t axis) {
    std::uint64_t x = i * 0x9E3779B97F4A7C15ULL ^
                      (j + 0x632BE59BD9B4E019ULL) * 0xBF58476D1CE4E5B9ULL ^
                      (k * 0x94D049BB133111EBULL + body * 0x2545F4914F6CDD1DULL + axis);
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ULL;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBULL;
    x ^= x >> 31;
    return static_cast<real>(x >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

} // namespace

/// Fills one grid column with particles of `material`, the top one at `top` (the column's
/// surface, at the jittered x, y) and the others h apart below it, round(depth / h) in all.
/// Returns the particles added.
index_t fill_column(model::ParticleCloud& cloud, const NodeGrid& grid,
                    const model::HeightField& top_surface, real top_level, bool flat_top, index_t i,
                    index_t j, real depth, index_t material, std::uint64_t body) {
    const real h = grid.h;
    const auto layers = static_cast<index_t>(std::lround(depth / h));
    const real a = particle_jitter * h;
    for (index_t k = 0; k < layers; ++k) {
        const auto ui = static_cast<std::uint64_t>(i), uj = static_cast<std::uint64_t>(j);
        const auto uk = static_cast<std::uint64_t>(k);
        model::NodeInit node;
        const real x = i * h + a * jitter(ui, uj, uk, body, 0);
        const real y = j * h + a * jitter(ui, uj, uk, body, 1);
        real z = flat_top ? top_level : top_surface.z(x, y);
        if (!std::isfinite(z)) z = top_surface.node(i, j);
        z -= k * h;
        if (k > 0) z += a * jitter(ui, uj, uk, body, 2);
        node.position = {x, y, z};
        node.material = material;
        node.volume = h * h * h;
        cloud.add(node);
    }
    return layers;
}

void add_basal_nodes(PreparedCase& p) {
    // The solver's own sampling of a height field: one node per grid node that has a complete
    // grid triangle around it, with the area-weighted normal of the triangles around it and a
    // third of each one's area, so that the slip law acts over the area each node stands for.
    // Boundary id 0: `frana run` moves them to the index of the [gis] entry of [[basal]].
    model::SlidingSurface surface;
    surface.name = "the [gis] sliding surface";
    surface.geometry =
        model::HeightFieldSurface{std::make_shared<model::HeightField>(p.data.sliding_surface), {}};
    p.basal_nodes += model::sample_sliding_surface(surface, p.grid.h, 0, p.cloud);
}

/// Wall nodes: a top layer at the crest over the footprint, and columns down to the terrain
/// along its rim, with normals pointing out of the wall.
void add_wall_nodes(PreparedCase& p, const std::vector<WallFootprint>& walls) {
    const NodeGrid& g = p.grid;
    const model::HeightField& terrain = p.data.terrain;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const auto& cells = walls[w].cells;
        const real crest = walls[w].crest;
        for (index_t j = 0; j < g.ny; ++j)
            for (index_t i = 0; i < g.nx; ++i) {
                const real ground = terrain.node(i, j);
                if (cells[g.at(i, j)] == 0 || !(ground < crest)) continue;
                model::NodeInit node;
                node.flags = model::NodeFlag::wall;
                node.boundary = static_cast<index_t>(w);
                node.position = {i * g.h, j * g.h, crest};
                node.normal = Vec3::UnitZ();
                p.cloud.add(node);
                ++p.wall_nodes;
                // On the rim: a grid neighbour outside the footprint. A wall one node thick has
                // rims facing each other whose directions cancel; its column takes the first
                // outside direction, so that a thin dam still reaches down to the terrain.
                Vec3 out = Vec3::Zero(), first = Vec3::Zero();
                const index_t di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
                for (int k = 0; k < 4; ++k) {
                    const index_t ni = i + di[k], nj = j + dj[k];
                    if (ni < 0 || nj < 0 || ni >= g.nx || nj >= g.ny || cells[g.at(ni, nj)] == 0) {
                        out += Vec3(di[k], dj[k], 0);
                        if (first.isZero()) first = Vec3(di[k], dj[k], 0);
                    }
                }
                if (first.isZero()) continue;
                node.normal = out.isZero() ? first : out.normalized();
                for (index_t k = 1; crest - k * g.h > ground + 0.5 * g.h; ++k) {
                    node.position.z() = crest - k * g.h;
                    p.cloud.add(node);
                    ++p.wall_nodes;
                }
            }
    }
}

io::LocalPaths to_local(const Paths& paths, const NodeGrid& grid) {
    io::LocalPaths out;
    for (const auto& path : paths) {
        auto& local = out.emplace_back();
        for (const auto& q : path) local.push_back({q[0] - grid.x0, q[1] - grid.y0});
    }
    return out;
}

} // namespace frana::gis::pipeline

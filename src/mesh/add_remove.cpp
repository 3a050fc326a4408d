#include "mesh/add_remove.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/PointGrid.hpp"
#include "mesh/tet_geometry.hpp"

namespace frana::mesh {

std::vector<char> nodes_too_close(const model::ParticleCloud& cloud, const TetMesh& mesh,
                                  const AddRemoveParams& p) {
    const auto x = cloud.position();
    const real limit2 = (p.r_min * p.spacing) * (p.r_min * p.spacing);
    const real r_surface = std::min(p.r_min_surface, p.r_min) * p.spacing;
    const real surface_limit2 = r_surface * r_surface;
    const auto surface = [&](index_t v) { return cloud.has(v, model::NodeFlag::free_surface); };
    // Free-surface nodes with an interior moving node in a kept tet around them: the others are
    // in a sheet at most two layers thick, and stay.
    std::vector<char> backed(static_cast<std::size_t>(cloud.size()), 0);
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        if (std::any_of(t.begin(), t.end(),
                        [&](index_t v) { return !cloud.is_fixed(v) && !surface(v); }))
            for (index_t v : t) backed[v] = 1;
    }
    std::vector<char> remove(static_cast<std::size_t>(cloud.size()), 0);
    const auto loses = [&](index_t a, index_t b) {
        // Which of a, b to remove; invalid if neither may go.
        const bool fa = cloud.is_fixed(a), fb = cloud.is_fixed(b);
        if (fa && fb) return invalid_index;
        if (fa) return b;
        if (fb) return a;
        const bool sa = cloud.has(a, model::NodeFlag::free_surface);
        const bool sb = cloud.has(b, model::NodeFlag::free_surface);
        if (sa != sb) return sa ? b : a;
        return std::max(a, b);
    };
    for (const Tet& t : mesh.tets)
        for (const auto& edge : tet_edges) {
            const index_t a = t[edge[0]], b = t[edge[1]];
            if (remove[a] || remove[b]) continue;
            const real d2 = (x[a] - x[b]).squaredNorm();
            if (d2 >= limit2) continue;
            const index_t victim = loses(a, b);
            if (victim == invalid_index) continue;
            if (surface(victim) && (d2 >= surface_limit2 || (p.node_budget && !backed[victim])))
                continue;
            remove[victim] = 1;
        }
    return remove;
}

std::vector<model::NodeInit> nodes_to_add(const model::ParticleCloud& cloud, const TetMesh& mesh,
                                          const model::Solids& solids, const AddRemoveParams& p) {
    const auto x = cloud.position();
    const real long2 = (p.r_max * p.spacing) * (p.r_max * p.spacing);
    struct Candidate {
        real longest2;
        real volume;
        index_t tet;
        bool surface;
    };
    const bool any_quota = std::any_of(p.surface_quota.begin(), p.surface_quota.end(),
                                       [](index_t q) { return q > 0; });
    std::vector<Candidate> candidates;
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        if (std::all_of(t.begin(), t.end(), [&](index_t v) { return cloud.is_fixed(v); })) continue;
        // Tets on the free surface only within the quota: a node added there fills the
        // surface's concave spots at the next tessellation (the alpha shape of the denser set
        // keeps more of them) and adds volume that no particle brought; measured in the dam
        // break at L/25: +14 % by T = 3 when every such tet is refined.
        const bool surface = std::any_of(t.begin(), t.end(), [&](index_t v) {
            return cloud.has(v, model::NodeFlag::free_surface);
        });
        if (surface && !any_quota) continue;
        const auto l = squared_edges(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
        const real longest2 = *std::max_element(l.begin(), l.end());
        if (longest2 > long2)
            candidates.push_back({longest2,
                                  std::abs(signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]])), e,
                                  surface});
    }
    // Longest edge first; of the tets around one longest edge (equal keys), the largest.
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
        if (a.longest2 != b.longest2) return a.longest2 > b.longest2;
        if (a.volume != b.volume) return a.volume > b.volume;
        return a.tet < b.tet;
    });

    std::vector<model::NodeInit> out;
    PointGrid added(p.spacing);
    const auto mat = cloud.material();
    std::vector<index_t> quota = p.surface_quota;
    for (const Candidate& c : candidates) {
        const Tet& t = mesh.tets[c.tet];
        model::NodeInit node;
        for (index_t v : t) {
            node.position += 0.25 * x[v];
            node.velocity += 0.25 * cloud.velocity()[v];
            node.pressure += 0.25 * cloud.pressure()[v];
        }
        if (solids.contains(node.position) || added.any_within(node.position, p.spacing)) continue;
        std::map<index_t, int> votes;
        for (index_t v : t)
            if (!cloud.is_fixed(v)) ++votes[mat[v]];
        node.material = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                            return a.second < b.second;
                        })->first;
        if (c.surface) {
            const auto m = static_cast<std::size_t>(node.material);
            if (m >= quota.size() || quota[m] <= 0) continue;
            --quota[m];
        }
        node.volume = std::abs(signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]])) / 4;
        added.insert(node.position, static_cast<index_t>(out.size()));
        out.push_back(node);
    }
    return out;
}

std::vector<MissingVolume> missing_volume(const model::ParticleCloud& cloud,
                                          std::span<const real> volumes,
                                          std::span<const real> reference) {
    const std::size_t nmat = std::min(volumes.size(), reference.size());
    std::vector<index_t> active(nmat, 0), flying(nmat, 0);
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (cloud.is_fixed(i)) continue;
        const auto m = static_cast<std::size_t>(cloud.material()[i]);
        if (m >= nmat) continue;
        if (cloud.has(i, model::NodeFlag::active)) ++active[m];
        if (cloud.has(i, model::NodeFlag::isolated)) ++flying[m];
    }
    std::vector<MissingVolume> out(volumes.size());
    for (std::size_t m = 0; m < nmat; ++m) {
        if (active[m] == 0 || volumes[m] <= 0) continue;
        out[m].per_node = volumes[m] / static_cast<real>(active[m]);
        out[m].missing = reference[m] - volumes[m] - static_cast<real>(flying[m]) * out[m].per_node;
    }
    return out;
}

std::vector<index_t> surface_quota(const model::ParticleCloud& cloud, std::span<const real> volumes,
                                   std::span<const real> reference) {
    std::vector<index_t> quota(volumes.size(), 0);
    const auto missing = missing_volume(cloud, volumes, reference);
    for (std::size_t m = 0; m < missing.size(); ++m) {
        const MissingVolume& v = missing[m];
        if (v.per_node > 0 && v.missing >= v.per_node)
            quota[m] = static_cast<index_t>(std::floor(v.missing / v.per_node));
    }
    return quota;
}

AddRemoveCounts add_remove_particles(model::ParticleCloud& cloud, const TetMesh& mesh,
                                     const model::Solids& solids, const AddRemoveParams& p) {
    // Both decisions read the cloud as tessellated, before either changes it.
    const std::vector<char> remove = nodes_too_close(cloud, mesh, p);
    AddRemoveCounts counts;
    counts.removed = static_cast<index_t>(std::count(remove.begin(), remove.end(), 1));
    const auto tally = [](std::vector<index_t>& by_material, index_t m) {
        if (m < 0) return;
        if (static_cast<std::size_t>(m) >= by_material.size())
            by_material.resize(static_cast<std::size_t>(m) + 1, 0);
        ++by_material[static_cast<std::size_t>(m)];
    };
    const auto mat = cloud.material();
    for (index_t i = 0; i < cloud.size(); ++i)
        if (remove[static_cast<std::size_t>(i)]) tally(counts.removed_by_material, mat[i]);
    AddRemoveParams with_budget = p;
    if (p.node_budget) {
        std::vector<index_t>& quota = with_budget.surface_quota;
        quota.resize(std::max(quota.size(), counts.removed_by_material.size()), 0);
        for (std::size_t m = 0; m < counts.removed_by_material.size(); ++m)
            quota[m] += counts.removed_by_material[m];
    }
    const std::vector<model::NodeInit> add = nodes_to_add(cloud, mesh, solids, with_budget);
    for (const auto& node : add) tally(counts.added_by_material, node.material);
    if (counts.removed > 0) counts.new_index = cloud.remove(remove);
    for (const auto& node : add) cloud.add(node);
    counts.added = static_cast<index_t>(add.size());
    return counts;
}

} // namespace frana::mesh

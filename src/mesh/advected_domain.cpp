#include "mesh/advected_domain.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "mesh/tet_geometry.hpp"

namespace frana::mesh {

void AdvectedDomain::capture(const TetMesh& mesh, std::span<const Vec3> x) {
    d_.x.assign(x.begin(), x.end());
    d_.tets.clear();
    d_.tets.reserve(mesh.kept.size());
    for (index_t e : mesh.kept) d_.tets.push_back(mesh.tets[e]);
    d_.captured_of.resize(x.size());
    std::iota(d_.captured_of.begin(), d_.captured_of.end(), index_t{0});
    build_stars();
}

void AdvectedDomain::build_stars() {
    star_offset_.assign(d_.x.size() + 1, 0);
    for (const Tet& t : d_.tets)
        for (index_t v : t) ++star_offset_[static_cast<std::size_t>(v) + 1];
    std::partial_sum(star_offset_.begin(), star_offset_.end(), star_offset_.begin());
    star_.resize(static_cast<std::size_t>(star_offset_.back()));
    std::vector<index_t> fill(star_offset_.begin(), star_offset_.end() - 1);
    for (index_t k = 0; k < static_cast<index_t>(d_.tets.size()); ++k)
        for (index_t v : d_.tets[k]) star_[static_cast<std::size_t>(fill[v]++)] = k;
}

void AdvectedDomain::restore(AdvectedDomainData data) {
    const auto n = static_cast<index_t>(data.x.size());
    for (const Tet& t : data.tets)
        for (index_t v : t)
            if (v < 0 || v >= n)
                throw std::invalid_argument(fmt::format(
                    "advected domain: a tet has vertex {}, but {} positions were captured", v, n));
    for (index_t c : data.captured_of)
        if (c != invalid_index && (c < 0 || c >= n))
            throw std::invalid_argument(
                fmt::format("advected domain: a node maps to captured node {} of {}", c, n));
    d_ = std::move(data);
    build_stars();
}

void AdvectedDomain::renumber(std::span<const index_t> new_index, index_t size) {
    if (empty()) return;
    if (!new_index.empty()) {
        // Node c before the removal is node new_index[c] after it.
        std::vector<index_t> captured_of(static_cast<std::size_t>(size), invalid_index);
        for (std::size_t c = 0; c < new_index.size() && c < d_.captured_of.size(); ++c) {
            const index_t now = new_index[c];
            if (now != invalid_index && now < size) captured_of[now] = d_.captured_of[c];
        }
        d_.captured_of = std::move(captured_of);
    }
    d_.captured_of.resize(static_cast<std::size_t>(size), invalid_index);
}

void AdvectedDomain::clear() {
    d_ = {};
    star_offset_.clear();
    star_.clear();
}

bool AdvectedDomain::contains(const Tet& t, const Vec3& p) const {
    for (index_t v : t) {
        if (v >= static_cast<index_t>(d_.captured_of.size())) continue;
        const index_t c = d_.captured_of[v];
        if (c == invalid_index) continue;
        for (index_t s = star_offset_[c]; s < star_offset_[c + 1]; ++s) {
            const Tet& old = d_.tets[static_cast<std::size_t>(star_[s])];
            const Vec3 &a = d_.x[old[0]], &b = d_.x[old[1]], &cc = d_.x[old[2]], &d = d_.x[old[3]];
            const real volume = signed_volume(a, b, cc, d);
            if (!(volume > 0)) continue; // turned inside out by the move: no reliable inside
            // Barycentric coordinates of p: the sub-volumes with p in place of each vertex.
            const real tol = -1e-12 * volume;
            if (signed_volume(p, b, cc, d) < tol) continue;
            if (signed_volume(a, p, cc, d) < tol) continue;
            if (signed_volume(a, b, p, d) < tol) continue;
            if (signed_volume(a, b, cc, p) < tol) continue;
            return true;
        }
    }
    return false;
}

bool AdvectedDomain::has_edge(index_t a, index_t b) const {
    const auto captured = [this](index_t v) {
        return v >= 0 && v < static_cast<index_t>(d_.captured_of.size()) ? d_.captured_of[v]
                                                                         : invalid_index;
    };
    const index_t ca = captured(a), cb = captured(b);
    if (ca == invalid_index || cb == invalid_index) return false;
    for (index_t s = star_offset_[ca]; s < star_offset_[ca + 1]; ++s) {
        const Tet& old = d_.tets[static_cast<std::size_t>(star_[s])];
        if (old[0] == cb || old[1] == cb || old[2] == cb || old[3] == cb) return true;
    }
    return false;
}

bool AdvectedDomain::has_all_edges(const Tet& t) const {
    for (const auto& e : tet_edges)
        if (!has_edge(t[e[0]], t[e[1]])) return false;
    return true;
}

void AdvectedDomain::find_contacts(std::span<const model::Flags> flags) {
    // The fixed nodes by captured index: a fixed node is never removed, so each maps.
    std::vector<char> fixed(d_.x.size(), 0);
    const auto n = std::min(flags.size(), d_.captured_of.size());
    for (std::size_t i = 0; i < n; ++i)
        if (d_.captured_of[i] != invalid_index && model::is_fixed(flags[i]))
            fixed[static_cast<std::size_t>(d_.captured_of[i])] = 1;
    touched_fixed_.assign(flags.size(), 0);
    for (std::size_t i = 0; i < n; ++i) {
        const index_t c = d_.captured_of[i];
        if (c == invalid_index || model::is_fixed(flags[i])) continue;
        for (index_t s = star_offset_[c]; s < star_offset_[c + 1] && !touched_fixed_[i]; ++s)
            for (index_t v : d_.tets[static_cast<std::size_t>(star_[s])])
                if (fixed[static_cast<std::size_t>(v)]) touched_fixed_[i] = 1;
    }
}

bool AdvectedDomain::has_all_contacts(const Tet& t, std::span<const model::Flags> flags) const {
    const auto touched = [this](index_t v) {
        return v < static_cast<index_t>(touched_fixed_.size()) && touched_fixed_[v] != 0;
    };
    for (const auto& e : tet_edges) {
        const index_t a = t[e[0]], b = t[e[1]];
        const bool fa = model::is_fixed(flags[a]), fb = model::is_fixed(flags[b]);
        if (fa && fb) continue;
        if (fa ? !touched(b) : fb ? !touched(a) : !has_edge(a, b)) return false;
    }
    return true;
}

} // namespace frana::mesh

#include "solve/PressureConstraints.hpp"

#include <numeric>

#include "core/parallel.hpp"
#include "fem/dirichlet.hpp"

namespace frana::solve {

index_t PressureConstraints::impose(const StepState& state, real surface_release,
                                    bool weak_surface) {
    const index_t n = state.size();
    increment_.resize(static_cast<std::size_t>(n));
    parallel_for(n, [&](index_t eq) {
        increment_[eq] = weak_surface ? 0.0 : -state.p_old[eq] / surface_release;
    });
    return pin_floating_groups(state, weak_surface);
}

index_t PressureConstraints::pin_floating_groups(const StepState& state, bool weak_surface) {
    const index_t n = state.size();
    const std::vector<char>& free_surface = state.free_surface;
    const fem::P1Pattern& pattern = state.pattern;
    if (weak_surface)
        known_.assign(static_cast<std::size_t>(n), 0);
    else
        known_.assign(free_surface.begin(), free_surface.end());
    // Components of the solved rows, joined through the elements; one that no element joins to
    // a free-surface node has a pressure the equation fixes only up to a constant.
    std::vector<index_t> parent(static_cast<std::size_t>(n));
    std::iota(parent.begin(), parent.end(), index_t{0});
    const auto root = [&](index_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    std::vector<char> anchored(static_cast<std::size_t>(n), 0);
    for (index_t k = 0; k < pattern.tets(); ++k) {
        const auto& e = pattern.tet_equations(k);
        index_t first = invalid_index;
        bool surface = false;
        for (index_t eq : e) {
            if (free_surface[eq]) {
                surface = true;
                continue;
            }
            if (first == invalid_index)
                first = root(eq);
            else
                parent[root(eq)] = first;
        }
        if (surface && first != invalid_index) anchored[first] = 1;
    }
    for (index_t eq = 0; eq < n; ++eq)
        if (!free_surface[eq] && anchored[eq]) anchored[root(eq)] = 1;
    index_t pinned = 0;
    for (index_t eq = 0; eq < n; ++eq) {
        if (free_surface[eq]) continue;
        const index_t r = root(eq);
        if (anchored[r]) continue;
        anchored[r] = 1; // its first row holds the component's pressure at p^n
        known_[eq] = 1;
        increment_[eq] = 0;
        ++pinned;
    }
    return pinned;
}

void PressureConstraints::apply_row(fem::CsrMatrix& A, index_t eq, std::span<real> lift) const {
    fem::apply_dirichlet_row(A, eq, lift, known_, increment_);
}

} // namespace frana::solve

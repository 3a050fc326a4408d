#include "solve/volume_source.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "mesh/tet_geometry.hpp"

namespace frana::solve {

void VolumeSource::spread(const model::ParticleCloud& cloud, const StepState& state,
                          const ElementStates& elements, std::span<const real> rates) {
    const bool any = std::any_of(rates.begin(), rates.end(), [](real s) { return s != 0; });
    rate_.clear();
    if (!any) return;
    const fem::P1Pattern& pattern = state.pattern;
    const index_t ntets = pattern.tets();
    const std::size_t nm = rates.size();
    std::vector<real> volume(nm, 0), solved(nm, 0), vol(static_cast<std::size_t>(ntets));
    const auto x = cloud.position();
    for (index_t k = 0; k < ntets; ++k) {
        const auto& eqs = pattern.tet_equations(k);
        vol[k] =
            std::abs(mesh::signed_volume(x[state.dofs.node(eqs[0])], x[state.dofs.node(eqs[1])],
                                         x[state.dofs.node(eqs[2])], x[state.dofs.node(eqs[3])]));
        int moving = 0, rows = 0;
        for (int i = 0; i < 4; ++i) {
            moving += elements.materials(k)[i] >= 0 ? 1 : 0;
            rows += state.free_surface[eqs[i]] ? 0 : 1;
        }
        for (index_t m : elements.materials(k)) {
            if (m < 0 || static_cast<std::size_t>(m) >= nm) continue;
            volume[m] += vol[k] / moving;
            solved[m] += vol[k] / moving * rows / 4;
        }
    }
    std::vector<real> rate(nm, 0);
    for (std::size_t m = 0; m < nm; ++m)
        if (volume[m] > 0) rate[m] = rates[m] * volume[m] / std::max(solved[m], 0.1 * volume[m]);
    rate_.assign(static_cast<std::size_t>(ntets), 0);
    parallel_for(ntets, [&](index_t k) {
        int moving = 0;
        real s = 0;
        for (index_t m : elements.materials(k)) {
            if (m < 0) continue;
            ++moving;
            if (static_cast<std::size_t>(m) < nm) s += rate[m];
        }
        rate_[k] = moving > 0 ? s / moving : 0;
    });
}

} // namespace frana::solve

#pragma once
// The volume-relaxation source of the continuity equation (numerics.volume_relaxation): per
// material a volume rate s (1/s) asked of that material's elements, integral N_a (div v - s) = 0
// on the rows with a solved pressure. The driver sets the rates from each material's missing
// volume (sim/volume_relaxation.hpp); here they are spread over the step's elements.
//
// A free-surface node (p = 0) has no continuity equation, and the volume around it follows the
// flow. So that the material as a whole changes at the rate asked, each element's rate is the
// material's scaled by the material's volume over its share on the solved rows, sum over
// elements of |V| (solved vertices / 4); at most 10 times, where a sheet of free-surface nodes
// has almost no solved row left. An element's rate is the mean over its moving vertices.
#include <span>
#include <vector>

#include "model/ParticleCloud.hpp"
#include "solve/StepState.hpp"
#include "solve/element_state.hpp"

namespace frana::solve {

class VolumeSource {
public:
    /// The elements' rates for the materials' `rates` (empty or all zero: none).
    void spread(const model::ParticleCloud& cloud, const StepState& state,
                const ElementStates& elements, std::span<const real> rates);
    /// The rate of tet k, 1/s.
    [[nodiscard]] real at(index_t k) const { return rate_.empty() ? 0.0 : rate_[k]; }

private:
    std::vector<real> rate_; ///< per tet; empty without a source
};

} // namespace frana::solve

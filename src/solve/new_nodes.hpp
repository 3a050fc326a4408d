#pragma once
// The state of the nodes that join the flow at this step: the step's active nodes that did not
// take part in the last solve (not NodeFlag::solved) take the mean pressure of their mesh
// neighbours that did, swept until every such node with a solved neighbour within a few edges
// has one. A wall node the flow has just reached would otherwise enter the incremental scheme
// with p^n = 0 under the water: its elements' gradient of p^n then drives the predictor, and
// the scheme spends the step undoing it. A basal node the flow has just reached takes the
// neighbours' mean velocity too (in its tangent plane): as an Eulerian node its v^n is the
// velocity of the material at that point, which is the arriving flow's, not rest.
#include <vector>

#include "model/ParticleCloud.hpp"
#include "solve/EulerianNodes.hpp"
#include "solve/StepState.hpp"

namespace frana::solve {

class NewNodes {
public:
    /// Sets state.p (and, on Eulerian nodes, v_old and v_iter) of the new nodes.
    void carry_state(const model::ParticleCloud& cloud, StepState& state,
                     const EulerianNodes& eulerian);

private:
    std::vector<char> known_;
    Field sum_;
    Fields velocity_;
    std::vector<int> count_;
};

} // namespace frana::solve

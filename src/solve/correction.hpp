#pragma once
// The velocity correction of the step (docs/design.md section 4): v = v~ + dt M^-1 D^T dp on the
// moving nodes. On the Lagrangian nodes the pressure force is D^T dp, integral dp grad N; on the
// Eulerian ones (slipping basal and free-slip wall nodes) -integral N grad dp, i.e. with the
// boundary term over the surface's faces added back, and only its tangential part (no flux
// through the surface). Dirichlet nodes keep v~.
#include <vector>

#include "solve/EulerianNodes.hpp"
#include "solve/StepState.hpp"
#include "solve/element_state.hpp"

namespace frana::solve {

class VelocityCorrection {
public:
    /// state.v_new from state.v_pred and state.dp.
    /// With `gradient_at_surface` (the weak free surface, solve/weak_surface.hpp) the
    /// free-surface nodes take -integral N grad dp too: their dp is solved, and D^T dp would add
    /// the push of dp on the surface's faces, which the pressure equation's Laplacian does not
    /// see.
    void apply(StepState& state, const ElementStates& elements, const EulerianNodes& eulerian,
               bool gradient_at_surface);

private:
    std::vector<real> dp_sum_;      ///< per tet, the sum of dp over its vertices
    std::vector<Vec3> dp_gradient_; ///< per tet, grad dp
};

} // namespace frana::solve

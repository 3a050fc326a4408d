#pragma once
// The rows pass of a Picard iteration: one pass over the rows of the step's pattern that
// assembles, from the element kernels (fem/tet_kernels.hpp),
// - the three scalar momentum matrices M/dt + K_ii (the i != j coupling lagged) and the
//   pressure matrix (1/rho + tau/dt) L;
// - per node, the lumped mass, the projection pi of grad p^n (the volume-weighted mean of the
//   element gradients) and the momentum predictor's right-hand side
//   M (v^n / dt + g) - (lagged coupling) + (pressure force of p^n) - K_c v^k,
//   the pressure force being D^T p^n on the Lagrangian nodes and -integral N grad p^n on the
//   Eulerian ones (solve/correction.hpp says why);
// - then, row by row, the node-major momentum rows with the slip blocks and the Dirichlet
//   velocities eliminated, and the pressure matrix's known rows.
#include "solve/EulerianNodes.hpp"
#include "solve/MomentumSystem.hpp"
#include "solve/PressureConstraints.hpp"
#include "solve/PressureSystem.hpp"
#include "solve/StepState.hpp"
#include "solve/element_state.hpp"

namespace frana::solve {

/// Assembles the momentum and pressure systems of the iteration; sets state.projection and
/// state.mass.
void assemble_systems(StepState& state, const ElementStates& elements,
                      const EulerianNodes& eulerian, const PressureConstraints& constraints,
                      const Vec3& gravity, MomentumSystem& momentum, PressureSystem& pressure);

} // namespace frana::solve

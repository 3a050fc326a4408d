#pragma once
// The "cg_amg" backend: hypre's conjugate gradients preconditioned by one BoomerAMG V-cycle.
// Only this header's factory is visible; hypre and MPI headers stay in HypreSolver.cpp.
#include <memory>

#include "solve/LinearSolver.hpp"

namespace frana::solve {

/// CG + BoomerAMG on one MPI rank (HMIS coarsening, ext+i interpolation, Pmax 2, strength
/// threshold 0.5, l1-Gauss-Seidel smoothing; PERFORMANCE.md). MPI is initialised on first
/// use if nobody did, and finalised at exit only then, so no mpirun is needed. MPI is
/// initialised with MPI_THREAD_FUNNELED: call these solvers from the thread that made the first.
[[nodiscard]] std::unique_ptr<LinearSolver> make_hypre_cg_amg();

} // namespace frana::solve

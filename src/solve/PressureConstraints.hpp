#pragma once
// The rows of the pressure system whose increment is known, not solved for:
// - the free surface, p = 0 (docs/design.md section 4), unless its condition is the weak one
//   (solve/weak_surface.hpp): the increment takes a free-surface
//   node's p^n to zero, 1/surface_release of the way per step. A node that the alpha shape
//   puts on the surface from inside the flow carries kPa there; zeroed at once, the solved
//   pressure kicks the nodes around it (docs/solver.md, "Surface release");
// - one row of each group of solved rows that no element joins to the free surface (a particle
//   wedged among wall nodes, a pocket with no surface), whose pressure the equation fixes only
//   up to a constant: held at p^n (dp = 0).
#include <span>
#include <vector>

#include "fem/CsrMatrix.hpp"
#include "solve/StepState.hpp"

namespace frana::solve {

class PressureConstraints {
public:
    /// The known rows of the step from state.free_surface, state.p_old and the pattern;
    /// returns how many floating groups were pinned. With `weak_surface` the free-surface rows
    /// are solved (solve/weak_surface.hpp) and only the pins are known.
    index_t impose(const StepState& state, real surface_release, bool weak_surface);

    /// True if row eq's increment is known.
    [[nodiscard]] bool known(index_t eq) const { return known_[eq] != 0; }
    /// The known increment of row eq (0 on a pinned row).
    [[nodiscard]] real increment(index_t eq) const { return increment_[eq]; }
    /// Makes row eq of A the identity of a known row, and adds the known values' part of the
    /// other rows to lift[eq] (fem::apply_dirichlet_row).
    void apply_row(fem::CsrMatrix& A, index_t eq, std::span<real> lift) const;

private:
    /// The pins of the floating groups (pins known_ and increment_ rows); returns the count.
    index_t pin_floating_groups(const StepState& state, bool weak_surface);

    std::vector<char> known_;
    Field increment_;
};

} // namespace frana::solve

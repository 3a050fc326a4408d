#include "solve/assembly.hpp"

#include "fem/tet_kernels.hpp"

namespace frana::solve {

void assemble_systems(StepState& state, const ElementStates& elements,
                      const EulerianNodes& eulerian, const PressureConstraints& constraints,
                      const Vec3& gravity, MomentumSystem& momentum, PressureSystem& pressure) {
    const real dt = state.dt;
    auto& scalar = momentum.scalar_matrices();
    using Terms = fem::P1Pattern::RowTerms<4, fem::StepRowSums>;
    state.pattern.assemble_rows<4, fem::StepRowSums>(
        {&scalar[0], &scalar[1], &scalar[2], &pressure.matrix()},
        [&](index_t k, index_t a) -> Terms {
            const TetState& e = elements.tet(k);
            const TetLoads& l = elements.loads(k);
            Terms t;
            fem::fractional_step_row(e.geometry, e.mu, e.rho, 1.0 / e.rho + e.tau / dt, dt,
                                     l.coupling_gradient, l.grad_p_old, l.p_old_sum,
                                     static_cast<int>(a), t.matrix, t.sums);
            return t;
        },
        [&](index_t eq, const fem::StepRowSums& s) {
            for (int i = 0; i < 3; ++i) state.projection[i][eq] = s.grad_p_old()[i] / s.volume();
            state.mass[eq] = s.mass();
            const index_t b = eulerian.slot(eq);
            const Vec3 convection = b == invalid_index ? Vec3::Zero() : eulerian.node(b).convection;
            // The pressure force on the Eulerian nodes: -integral N grad p. The boundary term
            // integral N p n over the surface's faces is a normal force in the continuum, but
            // the faces around a node of a curved or faceted surface are not normal to the
            // node's normal: against water slipping almost freely (h_slip = 1 m) its tangential
            // part, p times the faces' tilt, drove basal nodes under 200 m of water to 2000 m/s.
            Vec3 rhs;
            for (int i = 0; i < 3; ++i)
                rhs[i] = s.mass() * (state.v_old[i][eq] / dt + gravity[i] - convection[i]) -
                         s.coupling()[i] +
                         (b == invalid_index ? s.pressure_force()[i] : -s.grad_p_old()[i]);
            momentum.fill_rows(eq, rhs, eulerian);
            pressure.finish_row(eq, constraints, state, elements);
        });
}

} // namespace frana::solve

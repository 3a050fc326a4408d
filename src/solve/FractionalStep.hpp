#pragma once
// One time step of the incompressible Lagrangian flow on the kept tets of the step: the
// fractional-step scheme of the seed (eqs. 4.50-4.52) inside Picard iterations (4.58-4.59)
// with the mesh moved inside the iteration. DESIGN.md section 4:
//   momentum predictor  (M/dt + K) v~ = B + M v^n / dt       (K: symmetric viscous form;
//                                                              its i != j coupling lagged)
//   pressure            L_rho p = -D v~ / dt,  p = 0 on free-surface nodes
//   correction          v = v~ + dt M^-1 D^T p
// with M the lumped mass, D the P1 divergence (D u = integral N_a div u), L_rho the P1
// Laplacian weighted by 1/rho, B the body force. Wall nodes carry the wall's velocity
// (no-slip). Element density and viscosity on mixed elements are the means over the
// element's moving nodes.
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "fem/CsrMatrix.hpp"
#include "fem/DofMap.hpp"
#include "fem/P1Pattern.hpp"
#include "fem/tet_kernels.hpp"
#include "mesh/TetMesh.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"
#include "solve/LinearSolver.hpp"

namespace frana::solve {

struct FractionalStepParams {
    real dt = 1e-3;
    Vec3 gravity{0, 0, -9.81};
    int picard_max = 6;
    real picard_tol = 1e-2;
    std::string solver = "cg_jacobi"; ///< momentum systems (LinearSolver.hpp names)
    std::string pressure_solver;      ///< pressure systems; empty = `solver`
    real regularisation = 1000;       ///< N of the Bingham and frictional laws, s
    /// Predictor with p^n and a solve for the increment, stabilised by the projection term
    /// below. false: the seed's non-incremental form (no pressure in the predictor).
    bool incremental = true;
    /// Pressure stabilisation of the incremental form, tau (L p - D_w pi) with pi the nodal
    /// projection of grad p^n and tau = (c rho / dt + 4 mu / h^2 + 2 rho |v| / h)^-1; this
    /// is c (0 = no stabilisation). 1, the usual dynamic weighting, drains volume in flows
    /// whose pressure evolves (the term is lagged in p^n); 10 keeps the dam break's volume
    /// within 2 % and its wall pressure smoother than without (docs/solver-notes.md).
    real stabilisation = 10.0;
    SolveControls momentum{1e-8, 5000};
    /// 1e-6 of the right-hand side (the divergence of the predicted velocity): the state of
    /// bench_step's dam break after 10 steps agrees with 1e-8's to 9 digits (mean |v|, p, z),
    /// with 46 pressure iterations per step instead of 67 (1e-5: 36, differences at 1e-8).
    SolveControls pressure{1e-6, 5000};
};

struct StepReport {
    int picard_iterations = 0;
    real picard_change = 0; ///< |v_k - v_{k-1}| / |v_k| of the last iteration
    bool picard_converged = false;
    int momentum_iterations = 0;
    int pressure_iterations = 0;
    double assembly_seconds = 0;
    double solve_seconds = 0;          ///< all linear solves, setups included
    double momentum_seconds = 0;       ///< of which the momentum systems
    double pressure_setup_seconds = 0; ///< of which the pressure preconditioner setups
    index_t pushed_out_of_walls = 0;   ///< particles put back onto a wall after the move
};

class FractionalStep {
public:
    FractionalStep(FractionalStepParams params, const model::MaterialTable& materials,
                   std::vector<model::Wall> walls);

    /// Advances the cloud by dt on `mesh` (the tessellation of the cloud's current
    /// positions): new velocities and pressures of the active nodes, moving nodes moved by
    /// v dt, isolated nodes in free flight under gravity.
    StepReport advance(model::ParticleCloud& cloud, const mesh::TetMesh& mesh);

    /// The time step of the next advance() (adaptive stepping changes it between steps).
    void set_time_step(real dt) { params_.dt = dt; }
    [[nodiscard]] real time_step() const { return params_.dt; }

    /// Sets the pressure of the active nodes to the one that holds the fluid at rest against
    /// gravity on `mesh`: L_rho p = integral grad N . g (the weak form, whose boundary term on
    /// the walls carries the wall's reaction), p = 0 on the free surface. Hydrostatic in a
    /// tank, the pressure of the first instant in a collapsing column. Call it once before
    /// the first step: the incremental scheme starts from it.
    SolveReport initial_pressure(model::ParticleCloud& cloud, const mesh::TetMesh& mesh);

private:
    using Field = std::vector<real>;
    using Fields = std::array<Field, 3>;
    /// Per-tet state of a Picard iteration, in the pattern's tet order.
    struct TetState {
        fem::TetGeometry geometry; ///< at the iteration's positions
        real rho = 0;              ///< element density
        real mu = 0;               ///< element viscosity
        real tau = 0;              ///< pressure stabilisation
    };
    /// Per-tet terms of the right-hand sides, in the pattern's tet order.
    struct TetLoads {
        fem::Mat3 coupling_gradient; ///< grad v^k without its diagonal (lagged coupling)
        Vec3 grad_p_old;             ///< grad p^n
        real p_old_sum = 0;          ///< sum of p^n over the vertices
    };
    /// Per equation, what the element passes read of the tet's vertices, side by side.
    struct alignas(64) NodeState {
        Vec3 x;         ///< position of the iteration, x^n + dt v^k
        Vec3 v;         ///< v^k
        real p = 0;     ///< p^k
        real p_old = 0; ///< p^n (0 in the non-incremental form)
    };
    struct NodeLoad {
        Vec3 v;  ///< predicted velocity
        Vec3 pi; ///< projection of grad p^n
    };
    struct PressureLoad {
        real divergence = 0;    ///< -integral(div v~) / (4 dt)
        real stabilisation = 0; ///< tau |V| / dt
        Vec3 gradient_jump;     ///< grad p^n - the mean projection over the vertices
    };

    void carry_pressure_to_new_nodes(const model::ParticleCloud& cloud);

    FractionalStepParams params_;
    const model::MaterialTable& materials_;
    std::vector<model::Wall> walls_;
    model::Solids solids_;
    std::unique_ptr<LinearSolver> momentum_solver_;
    std::unique_ptr<LinearSolver> pressure_solver_;
    fem::DofMap dofs_;
    fem::P1Pattern pattern_;
    std::array<fem::CsrMatrix, 3> momentum_matrix_;
    fem::CsrMatrix pressure_matrix_;
    std::vector<fem::Mat4> mat_buffer_;
    std::vector<fem::Vec4> vec_buffer_;
    // Work arrays of advance(), kept from step to step (no new pages once they are large
    // enough).
    std::vector<NodeState> node_;
    std::vector<NodeLoad> node_load_;
    std::vector<std::array<index_t, 4>> tet_material_; ///< of the vertices; -1: fixed vertex
    std::vector<TetState> tet_;
    std::vector<TetLoads> loads_;
    std::vector<PressureLoad> pressure_load_;
    std::vector<real> dp_sum_;
    Fields v_old_, v_iter_, v_pred_, v_new_, wall_velocity_, projection_, momentum_rhs_;
    Field p_, p_old_, dp_, mass_, pressure_rhs_, surface_increment_, carry_sum_;
    std::vector<int> carry_count_;
    std::vector<char> wall_, free_surface_, known_;
};

} // namespace frana::solve

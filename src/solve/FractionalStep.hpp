#pragma once
// One time step of the incompressible Lagrangian flow on the kept tets of the step
// (docs/design.md sections 3 and 4): the fractional-step scheme of the seed (eqs. 4.50-4.52),
// incremental in the pressure, inside Picard iterations (4.58-4.59) with the mesh moved inside
// the iteration. advance() is the step; each phase lives in a file of its own:
//   solve/StepState.hpp             the per-equation arrays the phases share
//   solve/EulerianNodes.hpp         basal and free-slip wall nodes: slip blocks, transport, caps
//   solve/new_nodes.hpp             pressure and velocity of the nodes joining the flow
//   solve/PressureConstraints.hpp   the pressure's strong free-surface condition and pins
//   solve/weak_surface.hpp          the weak free-surface condition (Robin faces)
//   solve/element_state.hpp         per element: geometry, viscosity (rheologies), tau
//   solve/volume_source.hpp         the volume-relaxation source of the continuity equation
//   solve/assembly.hpp              the rows pass: momentum and pressure matrices, loads
//   solve/MomentumSystem.hpp        the node-major momentum predictor with the slip blocks
//   solve/PressureSystem.hpp        the pressure increment's right-hand side and solve
//   solve/correction.hpp            v = v~ + dt M^-1 D^T dp
// The particles are moved by the driver after the step (sim/move_particles.hpp).
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "mesh/TetMesh.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"
#include "model/SlidingSurface.hpp"
#include "model/Wall.hpp"
#include "model/slip_law.hpp"
#include "solve/EulerianNodes.hpp"
#include "solve/LinearSolver.hpp"
#include "solve/MomentumSystem.hpp"
#include "solve/PressureConstraints.hpp"
#include "solve/PressureSystem.hpp"
#include "solve/StepState.hpp"
#include "solve/correction.hpp"
#include "solve/element_state.hpp"
#include "solve/new_nodes.hpp"
#include "solve/volume_source.hpp"

namespace frana::solve {

struct FractionalStepParams {
    real dt = 1e-3;
    Vec3 gravity{0, 0, -9.81};
    int picard_max = 6;
    real picard_tol = 1e-2;
    std::string solver = "cg_jacobi"; ///< momentum systems (LinearSolver.hpp names)
    std::string pressure_solver;      ///< pressure systems; empty = `solver`
    real regularisation = 1000;       ///< N of the Bingham and frictional laws, s
    real slip_regularisation = 1000;  ///< N_slip of the basal slip law, s/m
    real penalty = 1e7;               ///< 1/eps of the basal no-flux penalty, Pa s/m
    bool basal_convection = false;    ///< K_c of seed 5.28 (NumericsSpec::basal_convection)
    /// Predictor with p^n and a solve for the increment, stabilised by the projection term
    /// below. false: the seed's non-incremental form (no pressure in the predictor).
    bool incremental = true;
    /// Start the Picard iterations from v^n + dt a^n (the last step's rate,
    /// ParticleCloud::acceleration); false: from v^n. The pressure increment starts from 0
    /// either way (FractionalStep::advance says why).
    bool extrapolate = true;
    /// Pressure stabilisation of the incremental form, tau (L p - D_w pi) with pi the nodal
    /// projection of grad p^n and tau = (c rho / dt + 4 mu / h^2 + 2 rho |v| / h)^-1; this
    /// is c (0 = no stabilisation). 1, the usual dynamic weighting, drains volume in flows
    /// whose pressure evolves (the term is lagged in p^n); 10 keeps the dam break's volume
    /// within 2 % and its wall pressure smoother than without (docs/solver.md).
    real stabilisation = 10.0;
    /// A free-surface node's pressure goes to zero over this many steps (1/surface_release of
    /// it per step; 1 = at once). A node that the alpha shape puts on the surface for a step
    /// from inside the flow carries kPa there; zeroed at once, the solved pressure kicks the
    /// nodes around it (the impulse wave's surface turned rough, a sheet ran ahead of its
    /// crest at 5 m/s; docs/solver.md).
    real surface_release = 2.0;
    /// The free surface's condition in the pressure equation: the weak one
    /// (solve/weak_surface.hpp), which keeps the surface nodes' continuity rows, or the strong
    /// p = 0 rows (with surface_release).
    bool weak_free_surface = false;
    SolveControls momentum{1e-8, 5000};
    /// 1e-4 of the right-hand side (the divergence of the predicted velocity), from dp = 0:
    /// the Koshizuka-Oka dam break at h = L/25 has the pressure of the 1e-8 solve at the
    /// bottom of the back wall within 0.2 % at t = 0.14 s (2,299 against 2,303 Pa) with 6.8
    /// iterations per step instead of 24, bench_step 21 per step.
    SolveControls pressure{1e-4, 5000};
};

struct StepReport {
    int picard_iterations = 0;
    real picard_change = 0; ///< |v_k - v_{k-1}| / |v_k| of the last iteration
    bool picard_converged = false;
    int momentum_iterations = 0;
    int pressure_iterations = 0;
    double assembly_seconds = 0;
    /// All linear solves, setups included, as wall time: on two threads or more the pressure
    /// setup runs beside the momentum solve and the pressure right-hand side, and only the
    /// part of the two not hidden by the other counts.
    double solve_seconds = 0;
    double momentum_seconds = 0;       ///< of which the momentum systems
    double pressure_setup_seconds = 0; ///< of which the pressure preconditioner setups
    double pressure_solve_seconds = 0; ///< and the pressure iterations
    index_t basal_nodes = 0;           ///< active basal nodes (unknowns of the step)
    index_t slipping_nodes = 0;        ///< of which with slip (h_slip > 0)
    index_t capped_nodes = 0;          ///< Eulerian nodes slowed to the material above them
    index_t pinned_pressures = 0;      ///< floating groups whose pressure was held at p^n
};

/// What a step takes besides the cloud and its mesh.
struct StepInputs {
    real dt = 1e-3; ///< the step's time step (adaptive stepping changes it between steps)
    /// Per material, a volume rate (1/s) the continuity equation asks of that material's
    /// elements (solve/volume_source.hpp); empty or zero: div v = 0. The driver sets it from
    /// the material's missing volume (numerics.volume_relaxation).
    std::span<const real> dilatation{};
};

class FractionalStep {
public:
    /// `walls` and `surfaces` are the case's ([[basal]] in the order of the file: a basal
    /// node's boundary id is its index there); the walls must outlive the scheme. The surfaces'
    /// slip laws must cover every material that reaches them.
    FractionalStep(FractionalStepParams params, const model::MaterialTable& materials,
                   const std::vector<model::Wall>& walls,
                   const std::vector<model::SlidingSurface>& surfaces = {});

    /// One step on `mesh` (the tessellation of the cloud's current positions): the new
    /// velocities, accelerations and pressures of the active nodes (NodeFlag::solved marks
    /// them). The cloud's positions are not changed: the driver moves the particles
    /// (sim/move_particles.hpp).
    StepReport advance(model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                       const StepInputs& inputs);

    /// Sets the pressure of the active nodes to the one that holds the fluid at rest against
    /// gravity on `mesh` (PressureSystem::hydrostatic): hydrostatic in a tank, the pressure of
    /// the first instant in a collapsing column. Call it once before the first step: the
    /// incremental scheme starts from it.
    SolveReport initial_pressure(model::ParticleCloud& cloud, const mesh::TetMesh& mesh);

private:
    /// The step's equations, their state from the cloud and the kinds of their nodes.
    void begin_step(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh, real dt);
    /// The Eulerian nodes, the new nodes' state, the first iterate, the known pressure rows and
    /// the elements' constant part: everything the iterations start from.
    void prepare_iterations(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                            std::span<const real> dilatation, StepReport& report);
    /// One Picard iteration: elements, systems, predictor, pressure, correction. Returns true
    /// once the iterate has converged.
    bool iterate(const model::ParticleCloud& cloud, int it, StepReport& report);
    /// Predictor and the pressure right-hand side, with the pressure preconditioner set up
    /// beside them.
    void predict(int it, StepReport& report);
    /// The converged iterate into the cloud: velocity, acceleration, pressure and its rate.
    void write_back(model::ParticleCloud& cloud) const;

    FractionalStepParams params_;
    const model::MaterialTable& materials_;
    const std::vector<model::Wall>& walls_;
    std::vector<std::vector<model::BasalSlip>> slip_; ///< [surface][material]
    bool stabilised_ = false;

    StepState state_;
    ElementStates elements_;
    EulerianNodes eulerian_;
    NewNodes new_nodes_;
    MomentumSystem momentum_;
    PressureConstraints constraints_;
    PressureSystem pressure_;
    VolumeSource source_;
    VelocityCorrection correction_;
};

} // namespace frana::solve

#pragma once
// The Eulerian nodes of a step: the basal nodes of the sliding surfaces with slip and the nodes
// of free-slip walls. They never move; their velocity is solved for, as the velocity of the
// material passing over them (docs/design.md section 4, seed 5.18-5.39). Here:
// - which of the step's fixed nodes are Eulerian (the others are Dirichlet: no-slip basal
//   nodes, walls), with their normal, tributary area and the directions they hold (v.n = 0);
// - the normal traction the mass exerts on each basal node (the friction threshold's normal
//   stress): the pressure plus the no-flux penalty's reaction;
// - each node's 3x3 block of the momentum predictor, K_slip = A [(1/eps) n n^T +
//   (1/beta~) (I - n n^T)] (the slip law: model/slip_law.hpp), from the Picard iterate;
// - the semi-Lagrangian transport of their velocity, (v.grad) v, which the Lagrangian scheme
//   lacks at a fixed point;
// - the cap of their speed at the fastest material around them.
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"
#include "model/slip_law.hpp"
#include "solve/StepState.hpp"
#include "solve/element_state.hpp"

namespace frana::solve {

/// An active Eulerian node of the step.
struct EulerianNode {
    index_t eq = 0;
    Vec3 n; ///< unit normal, to the flow
    /// Projector on the directions the node holds (v.n = 0): n n^T, or on a free-slip
    /// wall's edge or a corner with another solid the span of both normals.
    Eigen::Matrix3d held = Eigen::Matrix3d::Zero();
    real area = 0;       ///< tributary area
    index_t surface = 0; ///< its sliding surface; unused on a free-slip wall
    bool wall = false;   ///< a node of a free-slip wall: no tangential traction
    Eigen::Matrix3d block = Eigen::Matrix3d::Zero(); ///< K_slip of the iteration
    Vec3 convection = Vec3::Zero(); ///< (grad v) v of the iterate: K_c v per unit mass
    /// v.n of the last momentum solve at the node (in a step's first iteration the last
    /// step's, from the cloud): the no-flux penalty's reaction is -penalty v.n per unit area.
    real normal_velocity = 0;
};

struct SlipParams {
    real regularisation = 1000;      ///< N of the rheologies, s
    real slip_regularisation = 1000; ///< N_slip of the friction threshold, s/m
    real penalty = 1e7;              ///< 1/eps of the no-flux penalty, Pa s/m
    bool incremental = true;         ///< the predictor carries p^n (the normal stress's pressure)
    bool basal_convection = false;   ///< K_c of seed 5.28 instead of the transport
};

class EulerianNodes {
public:
    /// `walls` are the case's (a wall node's boundary id indexes them), `slip` the laws of
    /// model::basal_slip_table; both outlive this object.
    EulerianNodes(const std::vector<model::Wall>& walls,
                  const std::vector<std::vector<model::BasalSlip>>& slip)
        : walls_(walls), slip_(slip) {}

    /// Classifies the step's basal and free-slip wall nodes: slipping ones become Eulerian
    /// nodes, no-slip ones Dirichlet (state.dirichlet, velocity 0). h: the node spacing.
    void classify(const model::ParticleCloud& cloud, StepState& state, real h);
    /// v^n of each Eulerian node becomes the velocity at its departure point x - dt v^n on the
    /// wetted surface faces around it (state.v_old and v_iter).
    void transport(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh, StepState& state);
    /// K_slip (and K_c) of every node from the iterate of `state` and the elements.
    void update_blocks(const StepState& state, const ElementStates& elements,
                       const SlipParams& params);
    /// EulerianNode::normal_velocity from the iteration's momentum predictor (state.v_pred).
    void record_reactions(const StepState& state);
    /// Caps each node's speed at the fastest moving node it shares a kept tet with; returns
    /// how many were capped.
    index_t cap_speeds(StepState& state) const;

    [[nodiscard]] index_t size() const { return static_cast<index_t>(nodes_.size()); }
    [[nodiscard]] const EulerianNode& node(index_t b) const { return nodes_[b]; }
    /// The Eulerian node of equation eq, or invalid_index.
    [[nodiscard]] index_t slot(index_t eq) const { return slot_[eq]; }
    [[nodiscard]] bool is_eulerian(index_t eq) const { return slot_[eq] != invalid_index; }

private:
    /// The directions a free-slip wall node holds, as orthonormal rows (`count` of them).
    [[nodiscard]] Eigen::Matrix3d slip_wall_constraints(const model::ParticleCloud& cloud,
                                                        const StepState& state, index_t eq, real h,
                                                        int& count) const;

    const std::vector<model::Wall>& walls_;
    const std::vector<std::vector<model::BasalSlip>>& slip_; ///< [surface][material]
    std::vector<EulerianNode> nodes_;
    std::vector<index_t> slot_;                    ///< per equation: index into nodes_
    std::vector<index_t> star_start_, star_faces_; ///< surface faces around each node
    std::vector<Vec3> transported_;
};

} // namespace frana::solve

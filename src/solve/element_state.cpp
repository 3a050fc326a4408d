#include "solve/element_state.hpp"

#include <cmath>

#include "core/parallel.hpp"
#include "model/rheology.hpp"

namespace frana::solve {

real element_density(const model::ParticleCloud& cloud, const Tet& t,
                     const model::MaterialTable& materials) {
    const auto mat = cloud.material();
    real r = 0;
    int moving = 0;
    for (index_t v : t)
        if (!cloud.is_fixed(v)) {
            r += materials[mat[v]].density;
            ++moving;
        }
    return r / moving;
}

void ElementStates::prepare(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                            const StepState& state, const model::MaterialTable& materials) {
    const fem::P1Pattern& pattern = state.pattern;
    const index_t ntets = pattern.tets();
    const auto mat = cloud.material();
    material_.resize(static_cast<std::size_t>(ntets));
    tet_.resize(material_.size());
    loads_.resize(material_.size());
    node_.resize(static_cast<std::size_t>(state.size()));
    parallel_for(ntets, [&](index_t k) {
        const Tet& t = mesh.kept_tet(pattern.kept_index(k));
        for (int a = 0; a < 4; ++a) material_[k][a] = cloud.is_fixed(t[a]) ? -1 : mat[t[a]];
        tet_[k].rho = element_density(cloud, t, materials);
        real sum = 0;
        for (index_t eq : pattern.tet_equations(k)) sum += state.p_old[eq];
        loads_[k].p_old_sum = sum;
    });
}

void ElementStates::update(const model::ParticleCloud& cloud, const StepState& state,
                           const model::MaterialTable& materials, const ElementParams& params) {
    const real dt = state.dt;
    const auto x0 = cloud.position();
    const bool stabilised = params.stabilisation > 0;
    parallel_for(state.size(), [&](index_t eq) {
        const index_t node = state.dofs.node(eq);
        NodeState& q = node_[eq];
        q.x = x0[node];
        for (int i = 0; i < 3; ++i) {
            if (!state.fixed[eq]) q.x[i] += dt * state.v_iter[i][eq];
            q.v[i] = state.v_iter[i][eq];
        }
        q.p = state.p[eq];
        q.p_old = state.p_old[eq];
    });
    parallel_for(size(), [&](index_t k) {
        const auto& eqs = state.pattern.tet_equations(k);
        const std::array<const NodeState*, 4> q{&node_[eqs[0]], &node_[eqs[1]], &node_[eqs[2]],
                                                &node_[eqs[3]]};
        TetState& e = tet_[k];
        e.geometry = fem::tet_geometry(q[0]->x, q[1]->x, q[2]->x, q[3]->x);
        fem::ElementVector u;
        for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = q[a]->v;
        fem::Mat3 h = fem::velocity_gradient(e.geometry, u);
        const fem::Mat3 d = 0.5 * (h + h.transpose());
        const real p_e = 0.25 * (q[0]->p + q[1]->p + q[2]->p + q[3]->p);
        e.mu = model::element_viscosity(materials, material_[k], params.regularisation,
                                        d.squaredNorm(), p_e);
        e.d2 = d.squaredNorm();
        e.p = p_e;
        loads_[k].gradient_diagonal = h.diagonal();
        h.diagonal().setZero();
        loads_[k].coupling_gradient = h;
        if (stabilised) {
            // tau = (c rho / dt + 4 mu / h^2 + 2 rho |v| / h)^-1, |v| of the mean velocity.
            const real he = fem::element_length(e.geometry);
            Vec3 vbar = Vec3::Zero();
            for (int a = 0; a < 4; ++a)
                for (int i = 0; i < 3; ++i) vbar[i] += 0.25 * q[a]->v[i];
            e.tau = 1.0 / (params.stabilisation * e.rho / dt + 4.0 * e.mu / (he * he) +
                           2.0 * e.rho * vbar.norm() / he);
        } else {
            e.tau = 0;
        }
        // grad p^n: the stabilisation's, and the pressure force on the Eulerian nodes.
        const fem::Vec4 pe(q[0]->p_old, q[1]->p_old, q[2]->p_old, q[3]->p_old);
        loads_[k].grad_p_old = e.geometry.grad.transpose() * pe;
    });
}

} // namespace frana::solve

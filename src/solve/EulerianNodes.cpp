#include "solve/EulerianNodes.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <variant>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "core/parallel.hpp"

namespace frana::solve {

Eigen::Matrix3d EulerianNodes::slip_wall_constraints(const model::ParticleCloud& cloud,
                                                     const StepState& state, index_t eq, real h,
                                                     int& count) const {
    // Its face normals (one, or two on a box's edge), and the normal of each neighbouring
    // fixed node of another orientation whose plane passes through it (where the wall meets a
    // floor or another wall).
    Eigen::Matrix3d basis = Eigen::Matrix3d::Zero();
    count = 0;
    const auto add = [&](const Vec3& m) {
        Vec3 r = m;
        for (int k = 0; k < count; ++k) {
            const Vec3 e = basis.row(k).transpose();
            r -= r.dot(e) * e;
        }
        if (count < 3 && r.norm() > 0.1) basis.row(count++) = r.normalized().transpose();
    };
    const index_t node = state.dofs.node(eq);
    const Vec3& n = cloud.normal()[node];
    const model::Wall& wall = walls_[static_cast<std::size_t>(cloud.boundary()[node])];
    if (std::holds_alternative<model::BoxWall>(wall.geometry)) {
        // A box node's normal is the sum of the inward normals of the faces it is on.
        for (int i = 0; i < 3; ++i)
            if (std::abs(n[i]) > 1e-9) add(std::copysign(1.0, n[i]) * Vec3::Unit(i));
    } else {
        add(n);
    }
    const auto x = cloud.position();
    for (index_t slot : state.pattern.row_slots(eq))
        for (index_t other : state.pattern.tet_equations(slot / 4)) {
            const index_t q = state.dofs.node(other);
            if (q == node || !cloud.is_fixed(q)) continue;
            const Vec3& m = cloud.normal()[q];
            if (std::abs(m.dot(n)) > 0.99 || std::abs((x[node] - x[q]).dot(m)) > 1e-3 * h) continue;
            add(m);
        }
    return basis;
}

void EulerianNodes::classify(const model::ParticleCloud& cloud, StepState& state, real h) {
    const index_t n = state.size();
    nodes_.clear();
    slot_.assign(static_cast<std::size_t>(n), invalid_index);
    const auto mat = cloud.material();
    for (index_t eq = 0; eq < n; ++eq) {
        const index_t node = state.dofs.node(eq);
        if (model::on_slip_wall(cloud, walls_, node)) {
            // Free slip: only v.n = 0 (the penalty block of update_blocks), no law. A wall
            // node's tributary area is not kept: that of a lattice cell of the spacing, which
            // only scales the penalty. Held in two directions or more (on a box's edge, on the
            // line where the wall meets a floor), the node is a no-slip one: free along the
            // line, an Eulerian node's velocity has no restoring force but viscosity (the
            // divergence sees it at rest), and the pressure of a lopsided corner patch drove
            // such lines of a water flume to 100 m/s within 0.6 s.
            int count = 0;
            const Eigen::Matrix3d basis = slip_wall_constraints(cloud, state, eq, h, count);
            if (count >= 2) continue;
            EulerianNode b;
            b.eq = eq;
            b.n = cloud.normal()[node];
            b.held = basis.transpose() * basis;
            b.area = h * h;
            b.wall = true;
            state.dirichlet[eq] = 0;
            slot_[eq] = static_cast<index_t>(nodes_.size());
            nodes_.push_back(b);
            continue;
        }
        if (!cloud.has(node, model::NodeFlag::basal)) continue;
        const auto surface = static_cast<std::size_t>(cloud.boundary()[node]);
        // No-slip if any material over the node has h_slip = 0 (or none slides over it).
        bool slips = surface < slip_.size();
        bool reached = false;
        for (index_t slot : state.pattern.row_slots(eq))
            for (index_t other : state.pattern.tet_equations(slot / 4)) {
                const index_t v = state.dofs.node(other);
                if (cloud.is_fixed(v)) continue;
                reached = true;
                if (!slips) continue;
                const model::BasalSlip& law = slip_[surface][mat[v]];
                if (!law.defined || law.h_slip <= 0) slips = false;
            }
        if (!slips || !reached) {
            state.dirichlet[eq] = 1; // wall_velocity is 0 there
            continue;
        }
        EulerianNode b;
        b.eq = eq;
        b.n = cloud.normal()[node];
        b.held = b.n * b.n.transpose();
        // A node without a tributary area (a state written before areas were kept) gets the
        // area of a lattice cell of the spacing.
        b.area = cloud.area()[node] > 0 ? cloud.area()[node] : h * h;
        b.surface = static_cast<index_t>(surface);
        b.normal_velocity = b.n.dot(cloud.velocity()[node]);
        slot_[eq] = static_cast<index_t>(nodes_.size());
        nodes_.push_back(b);
    }
}

void EulerianNodes::update_blocks(const StepState& state, const ElementStates& elements,
                                  const SlipParams& params) {
    const real penalty = params.penalty;
    const real ns = params.slip_regularisation;
    parallel_for(size(), [&](index_t b) {
        EulerianNode& node = nodes_[b];
        const index_t eq = node.eq;
        const Vec3 v = at(state.v_iter, eq);
        const Eigen::Matrix3d& nn = node.held;
        const real u = (v - nn * v).norm();
        // The mean over the (tet, moving vertex) pairs at the node of each vertex's law: mu_b at
        // the tet's strain rate and pressure over h_slip, and tan(phi_b).
        real viscous = 0, tan_phi = 0;
        int pairs = 0;
        // The convective term of seed 5.28 (c = v on basal nodes, 0 on the Lagrangian ones) by
        // nodal integration, like K_slip: (K_c v)_a = m_a (grad v)_a v_a, with (grad v)_a the
        // volume-weighted mean of the gradients of the node's tets. The consistent element
        // form rho grad(v_e) sum_c integral(N_a N_c) v_c, lagged, blew up at the rim of a
        // spreading mass: a sliver's gradient is of order v / (its height), and dt times it
        // exceeds 1 there.
        fem::Mat3 gradient = fem::Mat3::Zero();
        real volume = 0;
        for (index_t slot : state.pattern.row_slots(eq)) {
            const index_t k = slot / 4;
            const TetState& e = elements.tet(k);
            const TetLoads& l = elements.loads(k);
            const real vol = fem::measure(e.geometry);
            fem::Mat3 g = l.coupling_gradient;
            g.diagonal() = l.gradient_diagonal;
            gradient += vol * g;
            volume += vol;
            if (node.wall) continue;
            for (index_t material : elements.materials(k)) {
                if (material < 0) continue;
                const model::BasalSlip& law = slip_[node.surface][material];
                viscous += model::viscous_slip(law, params.regularisation, e.d2, e.p);
                tan_phi += law.tan_phi;
                ++pairs;
            }
        }
        node.convection =
            params.basal_convection && volume > 0 ? Vec3(gradient * v / volume) : Vec3::Zero();
        if (node.wall) {
            node.block = node.area * penalty * nn;
            return;
        }
        viscous /= pairs;
        tan_phi /= pairs;
        // The normal traction of the predictor's equation: p^n, which the predictor carries
        // (the iterate's p in the non-incremental form, whose predictor has none), plus the
        // penalty's reaction.
        const real normal_stress = model::basal_normal_stress(
            params.incremental ? state.p_old[eq] : state.p[eq], -penalty * node.normal_velocity);
        const real slip = model::slip_coefficient(viscous, normal_stress, tan_phi, ns, u);
        node.block = node.area * (penalty * nn + slip * (Eigen::Matrix3d::Identity() - nn));
    });
}

/// In a step's first iteration the reaction is the last step's: the node's velocity in the cloud
/// is the last iterate, whose normal part the correction leaves as the predictor made it.
void EulerianNodes::record_reactions(const StepState& state) {
    parallel_for(size(), [&](index_t b) {
        EulerianNode& node = nodes_[b];
        node.normal_velocity = node.n.dot(at(state.v_pred, node.eq));
    });
}

/// An Eulerian node is a fixed point the material flows past: its momentum equation in the
/// Lagrangian scheme's form, (v^(n+1) - v^n) / dt = forces, lacks the transport (v.grad) v. A
/// steady pressure gradient along the surface, which in the flow balances that transport
/// (Bernoulli), then accelerated the node step after step without bound: 650 m/s at the
/// bottom of the Vajont's gorge after 20 s with the water at 50 m/s. Taken
/// semi-Lagrangian, the transport is bounded by construction: v^n becomes the velocity found
/// at the departure point x - dt v^n on the wetted surface faces around the node (faces of
/// kept tets whose three nodes are fixed; a no-slip node's velocity there is its own, zero),
/// linear on the face that holds the point's projection, or the nearest one. A node at rest, or
/// in a uniform slip, keeps its velocity exactly. The explicit K_c of seed 5.28
/// (numerics.basal_convection) replaces it when asked for.
void EulerianNodes::transport(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                              StepState& state) {
    const index_t nb = size();
    if (nb == 0) return;
    const real dt = state.dt;
    const auto x = cloud.position();
    const std::size_t faces = mesh.boundary_faces.size();
    // The slot of each face's Eulerian nodes, CSR by slot.
    star_start_.assign(static_cast<std::size_t>(nb) + 1, 0);
    const auto slot_of = [&](index_t node) -> index_t {
        const index_t eq = state.dofs.equation(node);
        return eq == invalid_index ? invalid_index : slot_[eq];
    };
    const auto surface_face = [&](std::size_t f) {
        if (mesh.free_surface_face[f]) return false;
        for (index_t v : mesh.boundary_faces[f])
            if (!cloud.is_fixed(v) || state.dofs.equation(v) == invalid_index) return false;
        return true;
    };
    for (std::size_t f = 0; f < faces; ++f) {
        if (!surface_face(f)) continue;
        for (index_t v : mesh.boundary_faces[f])
            if (const index_t b = slot_of(v); b != invalid_index) ++star_start_[b + 1];
    }
    for (index_t b = 0; b < nb; ++b) star_start_[b + 1] += star_start_[b];
    star_faces_.resize(static_cast<std::size_t>(star_start_[nb]));
    std::vector<index_t> fill(star_start_.begin(), star_start_.end() - 1);
    for (std::size_t f = 0; f < faces; ++f) {
        if (!surface_face(f)) continue;
        for (index_t v : mesh.boundary_faces[f])
            if (const index_t b = slot_of(v); b != invalid_index)
                star_faces_[fill[b]++] = static_cast<index_t>(f);
    }
    transported_.resize(static_cast<std::size_t>(nb));
    const auto velocity = [&](index_t node) { return at(state.v_old, state.dofs.equation(node)); };
    parallel_for(nb, [&](index_t b) {
        const EulerianNode& node = nodes_[b];
        const index_t self = state.dofs.node(node.eq);
        const Vec3 v = velocity(self);
        Vec3& out = transported_[b];
        out = v;
        if (v.squaredNorm() == 0) return;
        const Vec3 d = x[self] - dt * v;
        real best = -std::numeric_limits<real>::infinity();
        for (index_t k = star_start_[b]; k < star_start_[b + 1]; ++k) {
            const Tri& f = mesh.boundary_faces[static_cast<std::size_t>(star_faces_[k])];
            const Vec3 a = x[f[0]], e1 = x[f[1]] - a, e2 = x[f[2]] - a;
            // Barycentric coordinates of d's projection on the face's plane.
            const real g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
            const real det = g11 * g22 - g12 * g12;
            if (!(det > 0)) continue;
            const Vec3 r = d - a;
            const real r1 = r.dot(e1), r2 = r.dot(e2);
            real l1 = (g22 * r1 - g12 * r2) / det, l2 = (g11 * r2 - g12 * r1) / det;
            real l0 = 1 - l1 - l2;
            const real inside = std::min({l0, l1, l2}); // >= 0: the face holds it
            if (inside <= best) continue;
            best = inside;
            // Outside the face: the nearest of its points along the clamped coordinates.
            l0 = std::max(l0, 0.0);
            l1 = std::max(l1, 0.0);
            l2 = std::max(l2, 0.0);
            const real sum = l0 + l1 + l2;
            out = (l0 * velocity(f[0]) + l1 * velocity(f[1]) + l2 * velocity(f[2])) / sum;
            if (inside >= 0) break;
        }
        out -= node.held * out;
    });
    for (index_t b = 0; b < nb; ++b)
        for (int i = 0; i < 3; ++i)
            state.v_old[i][nodes_[b].eq] = state.v_iter[i][nodes_[b].eq] = transported_[b][i];
}

/// On a Navier bed the slip velocity is the lower end of the velocity profile above it: no
/// faster than the material it carries. Nothing else bounds a slipping node on the free
/// surface (p = 0: no friction threshold; mu / h_slip small) whose neighbours on the surface
/// are as free: at the upslope rim of a deposit at rest (cases/cougar) such nodes accelerated at
/// g sin(theta) to 245 m/s while the particles beside them stayed put. Each Eulerian node's
/// speed is therefore capped at the fastest moving node of the kept tets it belongs to (its
/// direction kept); a node of a flowing mass is left alone.
index_t EulerianNodes::cap_speeds(StepState& state) const {
    auto& v = state.v_iter;
    return tbb::parallel_reduce(
        tbb::blocked_range<index_t>(0, state.size(), 1024), index_t{0},
        [&](const tbb::blocked_range<index_t>& r, index_t capped) {
            for (index_t eq = r.begin(); eq != r.end(); ++eq) {
                if (slot_[eq] == invalid_index) continue;
                real limit2 = 0;
                for (index_t slot : state.pattern.row_slots(eq))
                    for (index_t other : state.pattern.tet_equations(slot / 4)) {
                        if (state.fixed[other]) continue;
                        real v2 = 0;
                        for (int i = 0; i < 3; ++i) v2 += v[i][other] * v[i][other];
                        limit2 = std::max(limit2, v2);
                    }
                real v2 = 0;
                for (int i = 0; i < 3; ++i) v2 += v[i][eq] * v[i][eq];
                if (v2 <= limit2) continue;
                const real scale = std::sqrt(limit2 / v2);
                for (int i = 0; i < 3; ++i) v[i][eq] *= scale;
                ++capped;
            }
            return capped;
        },
        std::plus<>());
}

} // namespace frana::solve

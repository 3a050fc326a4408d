#pragma once
// Element kernels of the linear (P1) tetrahedron: pure functions of the four vertex positions
// and the element's material state, returning small fixed-size matrices. They know nothing
// about the global system; assembly gathers and scatters.
//
// Physics: docs/design.md section 4. Balance rho Dv/Dt = div(sigma) + rho g, div v = 0,
// sigma = -p I + sigma_D(v), d = sym grad v; P1/P1 tetrahedra, lumped mass. The fractional-step
// operators (M, K, D, L, B) are those of seed eqs. 4.50-4.52.
//
// Conventions.
// - N_a (a = 0..3) are the P1 shape functions; their gradients are constant on the tet.
// - Vector fields are node-major: local dof 3 a + i is component i of node a. An ElementVector
//   holds the four nodal velocities (or forces) in that order.
// - Every integral is over the tet, of measure |V|: the kernels do not depend on the vertex
//   order, so an inverted tet (V < 0) gives the same matrices as its mirror ordering. Detecting
//   inversion is the caller's business (TetGeometry::volume keeps the sign).
// - A flat tet (V == 0) has zero gradients, so every kernel returns zero for it.
// - No allocations: everything is fixed-size Eigen, everything is inline.
#include <array>
#include <cmath>

#include "core/types.hpp"

namespace frana::fem {

using Mat3 = Eigen::Matrix<real, 3, 3>;
using Mat4 = Eigen::Matrix<real, 4, 4>;
using Vec4 = Eigen::Matrix<real, 4, 1>;           ///< one scalar per node (pressure)
using ShapeGradients = Eigen::Matrix<real, 4, 3>; ///< row a = grad N_a
using ElementVector = Eigen::Matrix<real, 12, 1>; ///< node-major: entry 3 a + i
using ElementMatrix = Eigen::Matrix<real, 12, 12>;
using DivergenceMatrix = Eigen::Matrix<real, 4, 12>;

/// Volume and the (constant) gradients of the four P1 shape functions of a tet.
struct TetGeometry {
    real volume = 0;                              ///< signed: negative when the tet is inverted
    ShapeGradients grad = ShapeGradients::Zero(); ///< grad.row(a) = grad N_a
};

/// From the 4 vertex positions. With J = [x1-x0, x2-x0, x3-x0], V = det(J) / 6 and
/// grad N_1..3 are the rows of J^-1 (N_a = barycentric coordinates), grad N_0 = -sum of the
/// others. grad is zero when V == 0 (a flat tet has no gradients).
[[nodiscard]] inline TetGeometry tet_geometry(const Vec3& x0, const Vec3& x1, const Vec3& x2,
                                              const Vec3& x3) {
    const Vec3 e1 = x1 - x0, e2 = x2 - x0, e3 = x3 - x0;
    // Rows of det(J) J^-1 are the cofactors e2 x e3, e3 x e1, e1 x e2.
    const Vec3 c1 = e2.cross(e3), c2 = e3.cross(e1), c3 = e1.cross(e2);
    const real det = e1.dot(c1);
    TetGeometry g;
    g.volume = det / 6.0;
    if (det == 0) return g;
    const real inv = 1.0 / det;
    g.grad.row(1) = inv * c1.transpose();
    g.grad.row(2) = inv * c2.transpose();
    g.grad.row(3) = inv * c3.transpose();
    g.grad.row(0) = -(g.grad.row(1) + g.grad.row(2) + g.grad.row(3));
    return g;
}

/// Measure of the tet, |V|: the weight of every integral below.
[[nodiscard]] inline real measure(const TetGeometry& g) {
    return std::abs(g.volume);
}

/// Lumped (row-sum) mass of each of the four nodes: m_a = sum_b integral rho N_a N_b = rho |V| / 4
/// (docs/design.md section 4; the M of seed eqs. 4.50-4.52; rho is the element density).
[[nodiscard]] inline real lumped_mass(const TetGeometry& g, real rho) {
    return 0.25 * rho * measure(g);
}

/// Body force on each of the four nodes for a constant acceleration g: b_a = integral rho g N_a
/// = rho g |V| / 4 (consistent and lumped coincide for constant rho g; docs/design.md section 4,
/// the B of seed eqs. 4.50-4.52).
[[nodiscard]] inline Vec3 body_force(const TetGeometry& g, real rho, const Vec3& gravity) {
    return (0.25 * rho * measure(g)) * gravity;
}

namespace detail {
/// The four nodal vectors of an ElementVector as a 4x3 row-major view (row a = node a).
[[nodiscard]] inline auto nodal_rows(const ElementVector& u) {
    return Eigen::Map<const Eigen::Matrix<real, 4, 3, Eigen::RowMajor>>(u.data());
}
/// The same view, writable.
[[nodiscard]] inline auto nodal_rows(ElementVector& u) {
    return Eigen::Map<Eigen::Matrix<real, 4, 3, Eigen::RowMajor>>(u.data());
}
} // namespace detail

/// Velocity gradient H_ij = du_i/dx_j = sum_a u_a[i] dN_a/dx_j (constant on the tet).
[[nodiscard]] inline Mat3 velocity_gradient(const TetGeometry& g, const ElementVector& u) {
    return detail::nodal_rows(u).transpose() * g.grad;
}

/// Element strain rate d = sym(grad u) = (H + H^T) / 2 from the four nodal velocities
/// (docs/design.md section 4).
[[nodiscard]] inline Mat3 strain_rate(const TetGeometry& g, const ElementVector& u) {
    const Mat3 h = velocity_gradient(g, u);
    return 0.5 * (h + h.transpose());
}

/// Shear-rate measure of the Bingham (Papanastasiou) law, gamma = sqrt(2 d:d) (docs/design.md
/// section 4). For simple shear u = (gamma y, 0, 0) it returns gamma.
[[nodiscard]] inline real shear_rate(const Mat3& d) {
    return std::sqrt(2.0 * d.squaredNorm());
}

/// Symmetric viscous stiffness (docs/design.md section 4, the K of seed eqs. 4.50-4.52):
///   a(u, w) = integral sigma_D(u) : grad w,  sigma_D = 2 mu sym(grad u), mu constant on the tet,
///   K_{(a,i),(b,j)} = mu |V| (delta_ij grad N_a . grad N_b + dN_a/dx_j dN_b/dx_i).
/// Symmetric positive semidefinite; its kernel is exactly the rigid motions (translations and
/// rotations), which the Laplacian form mu grad u : grad w would not leave free.
/// Prefer viscous_diagonal_blocks / viscous_coupling_force / viscous_force when the full
/// 12x12 is not needed.
[[nodiscard]] inline ElementMatrix viscous_stiffness(const TetGeometry& g, real mu) {
    const real c = mu * measure(g);
    const ShapeGradients& gr = g.grad;
    const Mat4 lap = gr * gr.transpose();
    ElementMatrix k;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            k.block<3, 3>(3 * a, 3 * b) =
                c * (lap(a, b) * Mat3::Identity() + gr.row(b).transpose() * gr.row(a));
    return k;
}

/// The three diagonal 4x4 blocks of viscous_stiffness (component i with itself):
///   K^i_ab = mu |V| (grad N_a . grad N_b + dN_a/dx_i dN_b/dx_i),  i = 0, 1, 2,
/// i.e. integral 2 mu sym(grad(u_i e_i)) : grad(w_i e_i). These are the matrices of the three
/// scalar systems when the i != j coupling is lagged in the Picard iteration (docs/design.md
/// section 4, seed eqs. 4.50-4.52). Each is symmetric positive semidefinite (constants in the
/// kernel).
[[nodiscard]] inline std::array<Mat4, 3> viscous_diagonal_blocks(const TetGeometry& g, real mu) {
    const real c = mu * measure(g);
    const ShapeGradients& gr = g.grad;
    const Mat4 lap = gr * gr.transpose();
    std::array<Mat4, 3> k;
    for (int i = 0; i < 3; ++i) k[i] = c * (lap + gr.col(i) * gr.col(i).transpose());
    return k;
}

/// Force of the off-diagonal (i != j) blocks of viscous_stiffness on the nodal velocities u:
///   f_{(a,i)} = sum_b sum_{j != i} K_{(a,i),(b,j)} u_{(b,j)}
///             = mu |V| sum_{j != i} dN_a/dx_j du_j/dx_i,
/// so that viscous_diagonal_blocks(g, mu)[i] * u_i + viscous_coupling_force(g, mu, u) equals
/// viscous_stiffness(g, mu) * u exactly (the lagged coupling of the Picard iteration, moved to
/// the right-hand side; docs/design.md section 4).
[[nodiscard]] inline ElementVector viscous_coupling_force(const TetGeometry& g, real mu,
                                                          const ElementVector& u) {
    Mat3 h = velocity_gradient(g, u);
    h.diagonal().setZero();
    ElementVector f;
    detail::nodal_rows(f) = (mu * measure(g)) * (g.grad * h);
    return f;
}

/// Matrix-free viscous force K u: f_a = integral sigma_D(u) grad N_a = |V| (2 mu d) grad N_a
/// (docs/design.md section 4). Equal to viscous_stiffness(g, mu) * u.
[[nodiscard]] inline ElementVector viscous_force(const TetGeometry& g, real mu,
                                                 const ElementVector& u) {
    const Mat3 sigma = (2.0 * mu) * strain_rate(g, u);
    ElementVector f; // sigma is symmetric, so row a of grad * sigma is (sigma grad N_a)^T
    detail::nodal_rows(f) = measure(g) * (g.grad * sigma);
    return f;
}

/// P1 divergence (docs/design.md section 4, the D of seed eqs. 4.50-4.52):
///   D_{a,(b,j)} = integral N_a dN_b/dx_j = |V|/4 dN_b/dx_j,  so (D u)_a = integral N_a div u.
/// All four rows are equal. Its transpose is (D^T p)_{(b,j)} = integral p dN_b/dx_j, i.e.
/// integral p div w, which by parts is MINUS integral w . grad p plus a boundary term: with this
/// D, a correction v = v~ - (dt/rho) grad p reads M v = M v~ + dt D^T p (up to the boundary
/// term, which vanishes where p = 0) and the pressure equation for D v = 0 is
/// dt L p = -rho D v~ (L below). Mind the signs when pairing these operators.
[[nodiscard]] inline DivergenceMatrix divergence(const TetGeometry& g) {
    Eigen::Matrix<real, 1, 12> row;
    Eigen::Map<Eigen::Matrix<real, 4, 3, Eigen::RowMajor>>(row.data()) =
        (0.25 * measure(g)) * g.grad;
    return row.replicate<4, 1>();
}

/// Matrix-free D u: integral div u = |V| trace(grad u); every entry of D u is a quarter of it.
[[nodiscard]] inline real integral_divergence(const TetGeometry& g, const ElementVector& u) {
    return measure(g) * velocity_gradient(g, u).trace();
}

/// Matrix-free D^T p for nodal pressures p: (D^T p)_{(b,j)} = integral p dN_b/dx_j
/// = |V| mean(p) dN_b/dx_j (see divergence() for its sign as a pressure force).
[[nodiscard]] inline ElementVector divergence_transpose(const TetGeometry& g, const Vec4& p) {
    ElementVector f;
    detail::nodal_rows(f) = (0.25 * measure(g) * p.sum()) * g.grad;
    return f;
}

/// P1 Laplacian (docs/design.md section 4, the L of seed eqs. 4.50-4.52):
///   L_ab = integral grad N_a . grad N_b = |V| grad N_a . grad N_b.
/// Symmetric positive semidefinite; each row sums to zero (constants are in the kernel).
/// Divide by the element density where the pressure equation needs integral (1/rho) grad.grad.
[[nodiscard]] inline Mat4 laplacian(const TetGeometry& g) {
    return measure(g) * (g.grad * g.grad.transpose());
}

/// Integral of grad N_a . w for a constant vector w, all four a: |V| grad N w. The weak form of
/// a body-force divergence (the right-hand side of the initial pressure, w = g).
[[nodiscard]] inline Vec4 gradient_load(const TetGeometry& g, const Vec3& w) {
    return Vec4(measure(g) * (g.grad * w));
}

/// Integral of N_a over the tet, |V| / 4: a node's share of the element's volume (the weight
/// of a nodal projection, the lumped mass over rho).
[[nodiscard]] inline real nodal_share(const TetGeometry& g) {
    return 0.25 * measure(g);
}

/// The length of the element for stabilisation: the edge of the regular tet of its volume,
/// (6 sqrt(2) |V|)^(1/3).
[[nodiscard]] inline real element_length(const TetGeometry& g) {
    return std::cbrt(6.0 * std::sqrt(2.0) * measure(g));
}

// Row-wise kernels: row a of an element operator, for assembly that computes each (tet, vertex)
// pair inside the row sums (P1Pattern::assemble_rows, gather_rows). Each equals the row of the
// whole-element kernel above.

/// What vertex a of a tet contributes to the nodal sums of a Picard iteration of the
/// fractional step (solve/assembly.hpp), by name. The entries are one vector so that the row
/// sums add them side by side.
struct StepRowSums {
    Eigen::Matrix<real, 11, 1> entries;

    /// integral N_a: the weight of the projection of grad p^n
    real& volume() { return entries[0]; }
    /// integral N_a grad p^n: the projection's numerator
    auto grad_p_old() { return entries.segment<3>(1); }
    /// lumped mass, rho |V| / 4
    real& mass() { return entries[4]; }
    /// the lagged i != j viscous force (viscous_coupling_force)
    auto coupling() { return entries.segment<3>(5); }
    /// D^T p^n (divergence_transpose)
    auto pressure_force() { return entries.segment<3>(8); }
    [[nodiscard]] real volume() const { return entries[0]; }
    [[nodiscard]] auto grad_p_old() const { return entries.segment<3>(1); }
    [[nodiscard]] real mass() const { return entries[4]; }
    [[nodiscard]] auto coupling() const { return entries.segment<3>(5); }
    [[nodiscard]] auto pressure_force() const { return entries.segment<3>(8); }

    static StepRowSums Zero() { return {Eigen::Matrix<real, 11, 1>::Zero()}; }
    StepRowSums& operator+=(const StepRowSums& o) {
        entries += o.entries;
        return *this;
    }
};

/// Row a of a tet's element matrices and vectors in a Picard iteration of the fractional step:
/// - matrix rows 0..2, column b: row a of viscous_diagonal_blocks(g, mu)[i] plus the lumped
///   mass over dt on the diagonal (M/dt + K_ii);
/// - matrix row 3: row a of laplacian(g) times `pressure_weight` (1/rho + tau/dt);
/// - `sums`: the entries a of the nodal vectors (StepRowSums), with `coupling_gradient` the
///   velocity gradient of the iterate without its diagonal, `grad_p_old` grad p^n and
///   `p_old_sum` the sum of p^n over the vertices.
inline void fractional_step_row(const TetGeometry& g, real mu, real rho, real pressure_weight,
                                real dt, const Mat3& coupling_gradient, const Vec3& grad_p_old,
                                real p_old_sum, int a, Eigen::Matrix<real, 4, 4>& matrix,
                                StepRowSums& sums) {
    const auto& gr = g.grad;
    const real vol = measure(g);
    const real c = mu * vol;
    for (int b = 0; b < 4; ++b) {
        const real lap = gr(a, 0) * gr(b, 0) + gr(a, 1) * gr(b, 1) + gr(a, 2) * gr(b, 2);
        for (int i = 0; i < 3; ++i) matrix(i, b) = c * (lap + gr(a, i) * gr(b, i));
        matrix(3, b) = (vol * lap) * pressure_weight;
    }
    const real mass = lumped_mass(g, rho);
    for (int i = 0; i < 3; ++i) matrix(i, a) += mass / dt;
    auto& e = sums.entries;
    e[0] = 0.25 * vol;
    for (int i = 0; i < 3; ++i) e[1 + i] = 0.25 * vol * grad_p_old[i];
    e[4] = mass;
    for (int i = 0; i < 3; ++i)
        e[5 + i] = c * (gr(a, 0) * coupling_gradient(0, i) + gr(a, 1) * coupling_gradient(1, i) +
                        gr(a, 2) * coupling_gradient(2, i));
    const real q = 0.25 * vol * p_old_sum;
    for (int i = 0; i < 3; ++i) e[8 + i] = q * gr(a, i);
}

/// Entry a of divergence_transpose for nodal values whose sum is `value_sum`:
/// integral q grad N_a = (|V| / 4 sum q) grad N_a.
[[nodiscard]] inline Vec3 divergence_transpose_row(const TetGeometry& g, real value_sum, int a) {
    const real q = 0.25 * measure(g) * value_sum;
    return Vec3(q * g.grad(a, 0), q * g.grad(a, 1), q * g.grad(a, 2));
}

/// grad N_a . w.
[[nodiscard]] inline real gradient_dot(const TetGeometry& g, int a, const Vec3& w) {
    return g.grad(a, 0) * w[0] + g.grad(a, 1) * w[1] + g.grad(a, 2) * w[2];
}

} // namespace frana::fem

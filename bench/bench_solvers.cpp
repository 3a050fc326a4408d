// The linear systems of a PFEM step at ~100k nodes, solved by every backend at 1 and 2 threads:
// a P1 pressure Poisson problem (p = 0 on the top layer) and a momentum-like scalar system
// (lumped mass / dt + one diagonal block of the viscous operator, viscosity jumping by 1e6
// across a plane, no-slip floor), on the Delaunay mesh of a jittered lattice in a box.
// Prints setup and solve times and iterations (medians of several repetitions): at 1e-8 from
// zero, at 1e-4 and 1e-5 from a warm start (the exact solution perturbed by a smooth 1% field,
// as the previous time step would be), and, for cg_amg, rebuilding the AMG hierarchy against
// keeping it over successive Picard-like solves. Printed, never asserted.
// Run: make bench (or build/bench/frana_bench_solvers [repetitions [solver...]]).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <dlfcn.h>
#include <fmt/format.h>
#include <omp.h>

#include "core/Stopwatch.hpp"
#include "core/memory.hpp"
#include "core/parallel.hpp"
#include "fem/DofMap.hpp"
#include "fem/P1Pattern.hpp"
#include "fem/dirichlet.hpp"
#include "fem/tet_kernels.hpp"
#include "mesh/Mesher.hpp"
#include "model/seeding.hpp"
#include "solve/LinearSolver.hpp"

namespace {

using frana::index_t;
using frana::real;
using frana::Vec3;
namespace fe = frana::fem;
namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace fs = frana::solve;

constexpr real h = 1.0;                     // node spacing, m (a landslide-scale mesh)
constexpr int nx = 68, ny = 68, nz = 20;    // (nx+1)(ny+1)(nz+1) = 99,981 nodes
constexpr real rho = 2000, dt = 1e-2;       // debris density, time step
constexpr real mu_low = 1.0, mu_high = 1e6; // viscosity on either side of x = nx h / 2
constexpr real pi = std::numbers::pi;

/// All threads a backend may use: TBB (assembly, CsrMatrix products), OpenMP (Eigen's sparse
/// products in the CG backends) and OpenBLAS's own pool (CHOLMOD's dense kernels).
class AllThreads {
public:
    explicit AllThreads(int threads) : tbb_(threads) {
        omp_set_num_threads(threads);
        using SetBlasThreads = void (*)(int);
        if (auto* set =
                reinterpret_cast<SetBlasThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
            set(threads);
    }

private:
    frana::ThreadLimit tbb_;
};

/// A linear system with its exact solution (to 1e-12) and a warm start 1% away from it.
struct System {
    std::string name;
    fe::CsrMatrix A;
    std::vector<real> b, exact, warm;
    index_t fixed = 0;
};

/// The mesh, its equations and the P1 pattern, shared by both systems.
struct Domain {
    fmo::ParticleCloud cloud;
    fm::Mesher mesher{params()};
    fe::DofMap dofs;
    fe::P1Pattern pattern;

    static fm::MesherParams params() {
        fm::MesherParams p;
        p.spacing = h;
        p.alpha_shape.alpha = 1.4;
        p.threads = 2;
        return p;
    }
    Domain() {
        fmo::Block block;
        block.material = 0;
        block.shape = fmo::Box{Vec3::Zero(), Vec3(nx * h, ny * h, nz * h)};
        block.lattice = fmo::Lattice::jittered;
        block.jitter = 0.15;
        for (const auto& p : fmo::block_points(block, h).position)
            cloud.add({.position = p, .material = 0});
        const auto& mesh = mesher.remesh(cloud, fmo::Solids{});
        dofs = fe::DofMap(mesh, cloud.size());
        pattern.build(mesh, dofs);
    }
    [[nodiscard]] Vec3 x(index_t eq) const { return cloud.position()[dofs.node(eq)]; }
    [[nodiscard]] fe::TetGeometry geometry(index_t k) const {
        const auto& t = mesher.mesh().kept_tet(k);
        const auto p = cloud.position();
        return fe::tet_geometry(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
    }
    [[nodiscard]] Vec3 centroid(index_t k) const {
        const auto& t = mesher.mesh().kept_tet(k);
        const auto p = cloud.position();
        return 0.25 * (p[t[0]] + p[t[1]] + p[t[2]] + p[t[3]]);
    }
};

/// A smooth field of amplitude 1 over the box.
real smooth(const Vec3& p) {
    return std::sin(2 * pi * p.x() / (nx * h)) * std::cos(2 * pi * p.y() / (ny * h)) *
           std::cos(pi * p.z() / (nz * h));
}

void finish(System& s, const std::vector<char>& fixed) {
    std::vector<real> zero(fixed.size(), 0.0);
    fe::apply_dirichlet(s.A, s.b, fixed, zero);
    s.fixed = static_cast<index_t>(std::count(fixed.begin(), fixed.end(), 1));
    auto solver = fs::make_linear_solver("cg_amg");
    solver->setup(s.A);
    s.exact.assign(s.b.size(), 0.0);
    fs::SolveControls tight;
    tight.relative_tolerance = 1e-12;
    if (!solver->solve(s.b, s.exact, tight).converged)
        fmt::print("warning: the reference solution of {} did not converge\n", s.name);
}

/// The exact solution perturbed by a smooth 1% field (zero where it is zero: Dirichlet rows).
void perturb(System& s, const Domain& d) {
    s.warm = s.exact;
    for (index_t i = 0; i < s.A.rows; ++i) s.warm[i] *= 1.0 + 0.01 * smooth(d.x(i));
}

/// dt L p = D v~: the P1 Laplacian with a smooth divergence source, p = 0 on the top layer.
System pressure_system(const Domain& d) {
    System s;
    s.name = "pressure Poisson (P1 Laplacian, p = 0 on the top layer)";
    std::vector<fe::Mat4> buffer;
    d.pattern.assemble_matrix(
        s.A, [&](index_t k) -> fe::Mat4 { return dt / rho * fe::laplacian(d.geometry(k)); },
        buffer);
    const index_t n = d.dofs.size();
    s.b.resize(static_cast<std::size_t>(n));
    std::vector<char> fixed(s.b.size(), 0);
    for (index_t i = 0; i < n; ++i) {
        const Vec3 p = d.x(i);
        s.b[i] = d.cloud.volume()[d.dofs.node(i)] * (1.0 + smooth(p)) * 1e-2;
        fixed[i] = p.z() > (nz - 0.5) * h;
    }
    finish(s, fixed);
    perturb(s, d);
    return s;
}

/// Viscosity of kept tet k: a jump by 1e6 across the plane x = nx h / 2.
real viscosity(const Domain& d, index_t k) {
    return d.centroid(k).x() < 0.5 * nx * h ? mu_high : mu_low;
}

/// (M/dt + K_00) u = M u_n / dt + rho g |V|/4 with a no-slip floor (u = 0 on the bottom layer).
System momentum_system(const Domain& d, int component,
                       const std::function<real(index_t)>& viscosity_factor) {
    System s;
    s.name = "momentum (M/dt + K_ii, viscosity jump 1e6, no-slip floor)";
    std::vector<fe::Mat4> buffer;
    d.pattern.assemble_matrix(
        s.A,
        [&](index_t k) -> fe::Mat4 {
            const fe::TetGeometry g = d.geometry(k);
            const real mu = viscosity(d, k) * viscosity_factor(k);
            const real m = fe::lumped_mass(g, rho) / dt;
            return fe::viscous_diagonal_blocks(g, mu)[component] + m * fe::Mat4::Identity();
        },
        buffer);
    const index_t n = d.dofs.size();
    s.b.resize(static_cast<std::size_t>(n));
    std::vector<char> fixed(s.b.size(), 0);
    for (index_t i = 0; i < n; ++i) {
        const Vec3 p = d.x(i);
        const real m = rho * d.cloud.volume()[d.dofs.node(i)];
        s.b[i] = m / dt * (0.5 + 0.5 * smooth(p)) + m * 9.81 * 0.3; // u_n and a slope's g
        fixed[i] = p.z() < 0.5 * h;
    }
    finish(s, fixed);
    perturb(s, d);
    return s;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Timing {
    std::vector<double> setup_ms, solve_ms, iterations;
    bool converged = true;
    void add(double setup, double solve, int its, bool ok) {
        setup_ms.push_back(1e3 * setup);
        solve_ms.push_back(1e3 * solve);
        iterations.push_back(its);
        converged = converged && ok;
    }
};

/// One backend on one system: setup, then a cold solve at 1e-8 and warm solves at 1e-4 and
/// 1e-5 (each from the same warm start), `reps` times.
void run_backend(const System& s, const std::string& name, int threads, int reps) {
    const AllThreads limit(threads);
    auto solver = fs::make_linear_solver(name);
    Timing cold, warm4, warm5;
    std::vector<real> x(s.b.size());
    for (int r = 0; r < reps; ++r) {
        frana::Stopwatch clock;
        solver->setup(s.A);
        const double setup = clock.seconds();
        const auto solve = [&](const std::vector<real>& x0, real tol, Timing& t) {
            x = x0;
            fs::SolveControls c;
            c.relative_tolerance = tol;
            c.max_iterations = 20000;
            clock.restart();
            const auto report = solver->solve(s.b, x, c);
            t.add(setup, clock.seconds(), report.iterations, report.converged);
        };
        solve(std::vector<real>(s.b.size(), 0.0), 1e-8, cold);
        solve(s.warm, 1e-4, warm4);
        solve(s.warm, 1e-5, warm5);
    }
    const auto cell = [](const Timing& t) {
        return fmt::format("{:9.1f} {:6.0f}{}", median(t.solve_ms), median(t.iterations),
                           t.converged ? " " : "!");
    };
    fmt::print("{:<10} {:>3} | {:9.1f} | {} | {} | {}\n", name, threads, median(cold.setup_ms),
               cell(cold), cell(warm4), cell(warm5));
}

/// cg_amg over `systems.size()` successive solves (the Picard iterations of one step, or the
/// three velocity components): a new hierarchy for each (setup) against the first one kept
/// (update). Each solve starts from `start(k)` and goes to `tol`.
void run_reuse(const std::string& label, const std::vector<const System*>& systems,
               const std::function<std::vector<real>(std::size_t)>& start, real tol, int threads,
               int reps) {
    const AllThreads limit(threads);
    for (const bool keep : {false, true}) {
        auto solver = fs::make_linear_solver("cg_amg");
        std::vector<double> setup_ms, solve_ms, total_ms;
        std::vector<std::vector<double>> its(systems.size());
        bool converged = true;
        for (int r = 0; r < reps; ++r) {
            double setup = 0, solve = 0;
            for (std::size_t k = 0; k < systems.size(); ++k) {
                const System& s = *systems[k];
                std::vector<real> x = start(k);
                fs::SolveControls c;
                c.relative_tolerance = tol;
                frana::Stopwatch clock;
                if (keep && k > 0)
                    solver->update(s.A);
                else
                    solver->setup(s.A);
                const auto report = solver->solve(s.b, x, c);
                // A rebuild of a kept hierarchy that no longer serves, inside solve(), is
                // setup time: the report's solve time leaves it out.
                const double total = clock.seconds();
                setup += total - report.solve_seconds;
                solve += report.solve_seconds;
                its[k].push_back(report.iterations);
                converged = converged && report.converged;
            }
            setup_ms.push_back(1e3 * setup);
            solve_ms.push_back(1e3 * solve);
            total_ms.push_back(1e3 * (setup + solve));
        }
        std::string per_solve;
        for (const auto& v : its) per_solve += fmt::format("{:>4.0f}", median(v));
        fmt::print("{:<34} {:>3} {:<8} | {:9.1f} {:9.1f} {:9.1f} | {}{}\n", label, threads,
                   keep ? "update" : "setup", median(setup_ms), median(solve_ms), median(total_ms),
                   per_solve, converged ? "" : " (not converged)");
    }
}

void print_header(const System& s) {
    fmt::print("\n{}: {} unknowns, {} nonzeros ({:.1f} per row), {} Dirichlet rows\n", s.name,
               s.A.rows, s.A.nonzeros(), static_cast<double>(s.A.nonzeros()) / s.A.rows, s.fixed);
    fmt::print("{:<10} {:>3} | {:>9} | {:>16} | {:>16} | {:>16}\n", "", "", "", "cold, 1e-8",
               "warm, 1e-4", "warm, 1e-5");
    fmt::print("{:<10} {:>3} | {:>9} | {:>9} {:>6}  | {:>9} {:>6}  | {:>9} {:>6}\n", "solver",
               "thr", "setup ms", "solve ms", "its", "solve ms", "its", "solve ms", "its");
}

/// A with every value times `factor`, and b likewise (same solution).
System scaled(const System& s, real factor) {
    System t = s;
    for (real& v : t.A.value) v *= factor;
    for (real& v : t.b) v *= factor;
    return t;
}

} // namespace

int main(int argc, char** argv) {
    frana::tune_allocator();
    const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    std::vector<std::string> names(argv + std::min(argc, 2), argv + argc);
    if (names.empty()) names = fs::linear_solver_names();
    const bool amg = std::find(names.begin(), names.end(), "cg_amg") != names.end();
    frana::Stopwatch clock;
    const Domain domain;
    const System pressure = pressure_system(domain);
    const auto uniform = [](index_t) { return 1.0; };
    const System momentum = momentum_system(domain, 0, uniform);
    fmt::print("mesh: {} nodes, {} kept tets; systems built in {:.1f} s; medians of {} runs\n",
               domain.cloud.size(), domain.mesher.mesh().kept_count(), clock.seconds(), reps);
    fmt::print("'!' marks a solve that did not converge\n");

    for (const System* s : {&pressure, &momentum}) {
        print_header(*s);
        for (const auto& name : names)
            for (const int threads : {1, 2}) run_backend(*s, name, threads, reps);
    }

    // Picard-like sequences for cg_amg: `setup` builds a hierarchy for every matrix, `update`
    // keeps the first one.
    if (!amg) return 0;
    fmt::print("\ncg_amg over successive systems: setup = new hierarchy each time, update = "
               "the first hierarchy kept\n");
    fmt::print("{:<34} {:>3} {:<8} | {:>9} {:>9} {:>9} | {}\n", "sequence", "thr", "mode",
               "setup ms", "solve ms", "total ms", "its per solve");
    // Picard iterations, simplest model: the matrix (and b) scaled by 1.01 each time.
    std::vector<System> p_seq, m_seq;
    for (int k = 0; k < 3; ++k) {
        p_seq.push_back(scaled(pressure, std::pow(1.01, k)));
        m_seq.push_back(scaled(momentum, std::pow(1.01, k)));
    }
    // A rougher Picard change: the viscosity moved by a smooth field, up to a factor 1.3
    // per iteration.
    std::vector<System> m_visc;
    for (int k = 0; k < 3; ++k)
        m_visc.push_back(momentum_system(domain, 0, [&, k](index_t t) {
            return std::pow(1.3, k * smooth(domain.centroid(t)));
        }));
    // The three velocity components of one Picard iteration (K_00, K_11, K_22).
    std::vector<System> m_comp;
    for (int i = 0; i < 3; ++i) m_comp.push_back(momentum_system(domain, i, uniform));

    const auto ptrs = [](const std::vector<System>& v) {
        std::vector<const System*> p;
        for (const auto& s : v) p.push_back(&s);
        return p;
    };
    const auto zero = [&](std::size_t) { return std::vector<real>(pressure.b.size(), 0.0); };
    // hypre runs on one thread whatever the limit; 2 is what a run would use.
    const int threads = 2;
    run_reuse("pressure x1.01^k, 1e-8 from 0", ptrs(p_seq), zero, 1e-8, threads, reps);
    run_reuse("momentum x1.01^k, 1e-8 from 0", ptrs(m_seq), zero, 1e-8, threads, reps);
    run_reuse(
        "pressure x1.01^k, 1e-5 warm", ptrs(p_seq), [&](std::size_t k) { return p_seq[k].warm; },
        1e-5, threads, reps);
    run_reuse(
        "momentum x1.01^k, 1e-5 warm", ptrs(m_seq), [&](std::size_t k) { return m_seq[k].warm; },
        1e-5, threads, reps);
    run_reuse("momentum mu*1.3^(k s), 1e-8 from 0", ptrs(m_visc), zero, 1e-8, threads, reps);
    run_reuse(
        "momentum mu*1.3^(k s), 1e-5 warm", ptrs(m_visc),
        [&](std::size_t k) { return m_visc[k].warm; }, 1e-5, threads, reps);
    run_reuse("momentum 3 components, 1e-8 f. 0", ptrs(m_comp), zero, 1e-8, threads, reps);
    return 0;
}

// The "cg_amg" backend: hypre's PCG with one BoomerAMG V-cycle as preconditioner, on one MPI
// rank. Debian's hypre is built with MPI and without OpenMP, so it runs on one thread whatever
// the thread limit. MPI is initialised here on first use (MPI_COMM_SELF: every process solves
// its own systems) and finalised at exit only if it was initialised here.
//
// The hypre matrix and vectors are kept from call to call: a new matrix of the same pattern
// only copies values, a new pattern of the same size keeps the vectors (PERFORMANCE.md: page
// faults cost ~11 us per 4 KiB page here).
#include "solve/HypreSolver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <fmt/format.h>
#include <mpi.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "core/Stopwatch.hpp"
#include "core/error.hpp"

namespace frana::solve {

namespace {

static_assert(std::is_same_v<HYPRE_Int, index_t> && std::is_same_v<HYPRE_BigInt, index_t>,
              "hypre must use 32-bit indices, as Frana does");
static_assert(std::is_same_v<HYPRE_Real, real> && std::is_same_v<HYPRE_Complex, real>);

/// MPI and hypre for the life of the process: initialised by the first solver, finalised at
/// exit (MPI only if we initialised it). `alive` tells destructors that run after the
/// finalisation (objects of static storage) to leave hypre alone.
class Runtime {
public:
    static void ensure() { static const Runtime runtime; }
    static bool alive() { return alive_.load(std::memory_order_acquire); }

    Runtime(const Runtime&) = delete;
    Runtime& operator=(const Runtime&) = delete;

private:
    Runtime() {
        int initialised = 0;
        MPI_Initialized(&initialised);
        if (!initialised) {
            int provided = 0;
            if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
                throw RuntimeFailure("cg_amg: MPI_Init_thread failed");
            owns_mpi_ = true;
        }
        if (HYPRE_Init() != 0) throw RuntimeFailure("cg_amg: HYPRE_Init failed");
        alive_.store(true, std::memory_order_release);
    }
    ~Runtime() {
        alive_.store(false, std::memory_order_release);
        HYPRE_Finalize();
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (owns_mpi_ && !finalised) MPI_Finalize();
    }

    bool owns_mpi_ = false;
    static inline std::atomic<bool> alive_{false};
};

void check(HYPRE_Int error, const char* call) {
    if (error == 0) return;
    char description[256] = {};
    HYPRE_DescribeError(error, description);
    HYPRE_ClearAllErrors();
    throw RuntimeFailure(fmt::format("cg_amg: {} failed: {}", call, description));
}

class HypreCgAmg final : public LinearSolver {
public:
    HypreCgAmg() { Runtime::ensure(); }
    ~HypreCgAmg() override {
        if (!Runtime::alive()) return; // process exit: hypre is gone, and so is the memory
        destroy_solvers();
        destroy_matrix();
        destroy_vectors();
    }
    HypreCgAmg(const HypreCgAmg&) = delete;
    HypreCgAmg& operator=(const HypreCgAmg&) = delete;

    void setup(const fem::CsrMatrix& A) override { prepare(A, false); }
    void update(const fem::CsrMatrix& A) override { prepare(A, true); }
    SolveReport solve(std::span<const real> b, std::span<real> x,
                      const SolveControls& controls) override;
    [[nodiscard]] std::string_view name() const override { return "cg_amg"; }

private:
    void prepare(const fem::CsrMatrix& A, bool keep_hierarchy);
    void resize(index_t n);
    void load_pattern(const fem::CsrMatrix& A);
    void load_values(const fem::CsrMatrix& A);
    void build_hierarchy();
    /// hypre's PCG on b_par_ from x_par_ (left with the result).
    void pcg(real tolerance, int max_iterations, SolveReport& report);
    void create_solvers();
    void destroy_solvers();
    void destroy_matrix();
    void destroy_vectors();
    void set_vector(HYPRE_IJVector v, const real* values);

    const fem::CsrMatrix* A_ = nullptr; ///< the matrix of the last setup, for the start residual
    index_t n_ = 0;
    std::vector<HYPRE_BigInt> index_; ///< 0 .. n-1: the rows, and the entries of the vectors
    std::vector<HYPRE_Int> row_size_; ///< nonzeros per row of the loaded pattern
    std::vector<index_t> row_start_;  ///< the loaded pattern
    std::vector<index_t> column_;
    HYPRE_IJMatrix ij_A_ = nullptr;
    HYPRE_ParCSRMatrix A_par_ = nullptr;
    HYPRE_IJVector ij_b_ = nullptr, ij_x_ = nullptr;
    HYPRE_ParVector b_par_ = nullptr, x_par_ = nullptr;
    HYPRE_Solver pcg_ = nullptr, amg_ = nullptr;
    bool stale_ = false;  ///< the hierarchy was built for an earlier matrix (update())
    real fresh_rate_ = 0; ///< decades of residual per iteration with a fresh hierarchy
    double setup_seconds_ = 0;
};

void HypreCgAmg::prepare(const fem::CsrMatrix& A, bool keep_hierarchy) {
    Stopwatch clock;
    A_ = &A;
    if (A.rows != n_) {
        destroy_solvers();
        destroy_matrix();
        destroy_vectors();
        resize(A.rows);
    }
    if (n_ == 0) {
        setup_seconds_ = clock.seconds();
        return;
    }
    const bool same_pattern = ij_A_ && A.row_start == row_start_ && A.column == column_;
    if (same_pattern) {
        load_values(A);
    } else {
        destroy_solvers(); // the hierarchy refers to the old matrix
        destroy_matrix();
        load_pattern(A);
    }
    if (keep_hierarchy && pcg_)
        stale_ = true;
    else
        build_hierarchy();
    setup_seconds_ = clock.seconds();
}

void HypreCgAmg::build_hierarchy() {
    destroy_solvers();
    create_solvers();
    check(HYPRE_ParCSRPCGSetup(pcg_, A_par_, b_par_, x_par_), "HYPRE_ParCSRPCGSetup");
    stale_ = false;
}

void HypreCgAmg::resize(index_t n) {
    n_ = n;
    index_.resize(static_cast<std::size_t>(n));
    for (index_t i = 0; i < n; ++i) index_[i] = i;
    if (n == 0) return;
    for (HYPRE_IJVector* v : {&ij_b_, &ij_x_}) {
        check(HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, v), "HYPRE_IJVectorCreate");
        check(HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR), "HYPRE_IJVectorSetObjectType");
        check(HYPRE_IJVectorInitialize(*v), "HYPRE_IJVectorInitialize");
        check(HYPRE_IJVectorAssemble(*v), "HYPRE_IJVectorAssemble");
    }
    void* object = nullptr;
    check(HYPRE_IJVectorGetObject(ij_b_, &object), "HYPRE_IJVectorGetObject");
    b_par_ = static_cast<HYPRE_ParVector>(object);
    check(HYPRE_IJVectorGetObject(ij_x_, &object), "HYPRE_IJVectorGetObject");
    x_par_ = static_cast<HYPRE_ParVector>(object);
}

void HypreCgAmg::load_pattern(const fem::CsrMatrix& A) {
    row_start_ = A.row_start;
    column_ = A.column;
    row_size_.resize(static_cast<std::size_t>(n_));
    for (index_t i = 0; i < n_; ++i) row_size_[i] = A.row_start[i + 1] - A.row_start[i];
    // Exact row sizes, all on this rank: hypre then writes the values straight into its CSR.
    const std::vector<HYPRE_Int> off_rank(static_cast<std::size_t>(n_), 0);
    check(HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n_ - 1, 0, n_ - 1, &ij_A_),
          "HYPRE_IJMatrixCreate");
    check(HYPRE_IJMatrixSetObjectType(ij_A_, HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType");
    check(HYPRE_IJMatrixSetDiagOffdSizes(ij_A_, row_size_.data(), off_rank.data()),
          "HYPRE_IJMatrixSetDiagOffdSizes");
    load_values(A);
    void* object = nullptr;
    check(HYPRE_IJMatrixGetObject(ij_A_, &object), "HYPRE_IJMatrixGetObject");
    A_par_ = static_cast<HYPRE_ParCSRMatrix>(object);
}

void HypreCgAmg::load_values(const fem::CsrMatrix& A) {
    check(HYPRE_IJMatrixInitialize(ij_A_), "HYPRE_IJMatrixInitialize");
    check(HYPRE_IJMatrixSetValues(ij_A_, n_, row_size_.data(), index_.data(), A.column.data(),
                                  A.value.data()),
          "HYPRE_IJMatrixSetValues");
    check(HYPRE_IJMatrixAssemble(ij_A_), "HYPRE_IJMatrixAssemble");
}

void HypreCgAmg::create_solvers() {
    // One V-cycle of BoomerAMG per CG iteration (PERFORMANCE.md).
    check(HYPRE_BoomerAMGCreate(&amg_), "HYPRE_BoomerAMGCreate");
    HYPRE_BoomerAMGSetCoarsenType(amg_, 10);      // HMIS
    HYPRE_BoomerAMGSetInterpType(amg_, 6);        // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg_, 2);         // at most 2 interpolation weights per row
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.5); // the usual value in 3D
    // Aggressive coarsening on the first level (multipass interpolation there): on the
    // 106k-node dam break of bench_step the setup takes 35 % less time and the iterations rise
    // from 26 to 35 per solve, about a tenth off the solves in all. Two levels, two paths or
    // other interpolations there measured slower.
    HYPRE_BoomerAMGSetAggNumLevels(amg_, 1);
    // l1-Gauss-Seidel, forward on the way down and backward on the way up, so that the
    // V-cycle is a symmetric operator, as CG needs; Gaussian elimination on the coarsest level.
    // (The symmetric l1 sweep, type 8, took 27 instead of 37 iterations on the 100k-node
    // pressure problem of bench_solvers, in about the same time.)
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 13, 1);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 14, 2);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 9, 3);
    HYPRE_BoomerAMGSetNumSweeps(amg_, 1);
    HYPRE_BoomerAMGSetMaxIter(amg_, 1);
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    // A node-major vector system (the coupled momentum predictor): coarsen and interpolate
    // each component on its own (hypre's unknown-based systems AMG; interleaved is its
    // default ordering of the functions).
    if (A_->block_size > 1) HYPRE_BoomerAMGSetNumFunctions(amg_, A_->block_size);

    check(HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg_), "HYPRE_ParCSRPCGCreate");
    HYPRE_ParCSRPCGSetTwoNorm(pcg_, 1); // stop on |b - A x| <= tol |b|, like the other backends
    HYPRE_ParCSRPCGSetPrintLevel(pcg_, 0);
    HYPRE_ParCSRPCGSetLogging(pcg_, 0);
    HYPRE_ParCSRPCGSetPrecond(pcg_, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup, amg_);
}

void HypreCgAmg::destroy_solvers() {
    if (pcg_) HYPRE_ParCSRPCGDestroy(pcg_);
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    pcg_ = amg_ = nullptr;
}

void HypreCgAmg::destroy_matrix() {
    if (ij_A_) HYPRE_IJMatrixDestroy(ij_A_);
    ij_A_ = nullptr;
    A_par_ = nullptr;
    row_start_.clear();
    column_.clear();
}

void HypreCgAmg::destroy_vectors() {
    if (ij_b_) HYPRE_IJVectorDestroy(ij_b_);
    if (ij_x_) HYPRE_IJVectorDestroy(ij_x_);
    ij_b_ = ij_x_ = nullptr;
    b_par_ = x_par_ = nullptr;
}

void HypreCgAmg::set_vector(HYPRE_IJVector v, const real* values) {
    check(HYPRE_IJVectorInitialize(v), "HYPRE_IJVectorInitialize");
    check(HYPRE_IJVectorSetValues(v, n_, index_.data(), values), "HYPRE_IJVectorSetValues");
    check(HYPRE_IJVectorAssemble(v), "HYPRE_IJVectorAssemble");
}

/// |b - A x|^2 and |b|^2, parallel over rows (TBB), summed in the same order in every run.
std::pair<real, real> residual_norms(const fem::CsrMatrix& A, std::span<const real> b,
                                     std::span<const real> x) {
    using Sums = std::pair<real, real>;
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<index_t>(0, A.rows, 4096), Sums{0, 0},
        [&](const tbb::blocked_range<index_t>& r, Sums s) {
            for (index_t i = r.begin(); i != r.end(); ++i) {
                real ax = 0;
                for (index_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k)
                    ax += A.value[k] * x[A.column[k]];
                s.first += (b[i] - ax) * (b[i] - ax);
                s.second += b[i] * b[i];
            }
            return s;
        },
        [](Sums a, Sums c) {
            return Sums{a.first + c.first, a.second + c.second};
        });
}

SolveReport HypreCgAmg::solve(std::span<const real> b, std::span<real> x,
                              const SolveControls& controls) {
    Stopwatch clock;
    SolveReport report;
    report.setup_seconds = setup_seconds_;
    // hypre's PCG always runs one iteration; a start that already meets the tolerance (a warm
    // start from a converged iterate) costs only this residual.
    const auto [rr, bb] = n_ > 0 ? residual_norms(*A_, b, x) : std::pair<real, real>{0, 0};
    if (bb == 0 || std::sqrt(rr) <= controls.relative_tolerance * std::sqrt(bb)) {
        if (bb == 0) std::fill(x.begin(), x.end(), 0.0);
        report.relative_residual = bb > 0 ? std::sqrt(rr / bb) : 0;
        report.converged = true;
        report.solve_seconds = clock.seconds();
        return report;
    }
    const real start = std::sqrt(rr / bb); // relative residual of the initial guess
    set_vector(ij_b_, b.data());
    set_vector(ij_x_, x.data());
    int limit = controls.max_iterations;
    if (stale_ && fresh_rate_ > 0) {
        // A kept hierarchy gets twice the iterations a fresh one would need, then gives way.
        const real decades = std::log10(start / controls.relative_tolerance);
        limit = std::min(limit, static_cast<int>(std::ceil(2 * decades / fresh_rate_)) + 2);
    }
    pcg(controls.relative_tolerance, limit, report);
    double rebuild_seconds = 0;
    if (!report.converged && stale_ && report.iterations < controls.max_iterations) {
        // The hierarchy kept by update() no longer preconditions this matrix well: build it
        // anew and go on from the iterate reached.
        Stopwatch rebuild;
        build_hierarchy();
        rebuild_seconds = rebuild.seconds();
        setup_seconds_ += rebuild_seconds;
        report.setup_seconds = setup_seconds_;
        const int first = report.iterations;
        pcg(controls.relative_tolerance, controls.max_iterations - first, report);
        report.iterations += first;
    } else if (report.converged && !stale_ && report.iterations > 0 &&
               report.relative_residual > 0) {
        fresh_rate_ = std::log10(start / report.relative_residual) / report.iterations;
    }
    check(HYPRE_IJVectorGetValues(ij_x_, n_, index_.data(), x.data()), "HYPRE_IJVectorGetValues");
    if (!report.converged) {
        // hypre's flag stays 0 when PCG stops on a breakdown or a stagnating step even if the
        // residual already meets the tolerance: judge by the true residual of the iterate.
        const auto [r_end, b_end] = residual_norms(*A_, b, x);
        report.relative_residual = std::sqrt(r_end / b_end);
        report.converged = report.relative_residual <= controls.relative_tolerance;
    }
    report.solve_seconds = clock.seconds() - rebuild_seconds;
    return report;
}

void HypreCgAmg::pcg(real tolerance, int max_iterations, SolveReport& report) {
    HYPRE_ParCSRPCGSetTol(pcg_, tolerance);
    HYPRE_ParCSRPCGSetMaxIter(pcg_, max_iterations);
    const HYPRE_Int error = HYPRE_ParCSRPCGSolve(pcg_, A_par_, b_par_, x_par_);
    // Not converging (iteration limit, breakdown) is reported, not thrown.
    if (error != 0 && !HYPRE_CheckError(error, HYPRE_ERROR_CONV))
        check(error, "HYPRE_ParCSRPCGSolve");
    HYPRE_ClearAllErrors();
    HYPRE_Int iterations = 0, converged = 0;
    HYPRE_Real residual = 0;
    HYPRE_ParCSRPCGGetNumIterations(pcg_, &iterations);
    HYPRE_ParCSRPCGGetFinalRelativeResidualNorm(pcg_, &residual);
    HYPRE_PCGGetConverged(pcg_, &converged);
    report.iterations = iterations;
    report.relative_residual = residual;
    report.converged = converged != 0;
}

} // namespace

std::unique_ptr<LinearSolver> make_hypre_cg_amg() {
    return std::make_unique<HypreCgAmg>();
}

} // namespace frana::solve

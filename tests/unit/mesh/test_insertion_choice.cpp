#include <gtest/gtest.h>

#include "mesh/insertion_choice.hpp"

namespace {

using frana::mesh::InsertionChoice;

// A machine whose insertion times per point are those measured on the dam break (relative to
// the idle parallel insertion): idle, the sequential insertion costs 1.3; beside a busy
// process, the parallel one costs 2.7 times the sequential.
struct Machine {
    bool loaded = false;
    [[nodiscard]] double seconds(bool parallel) const {
        if (loaded) return parallel ? 2.7 : 1.0;
        return parallel ? 1.0 : 1.3;
    }
};

/// Runs `calls` tessellations of one point each on `machine`; returns their cost, and the cost
/// had every call taken the faster insertion.
std::pair<double, double> run(InsertionChoice& choice, const Machine& machine, int calls) {
    double cost = 0, best = 0;
    for (int i = 0; i < calls; ++i) {
        const bool parallel = choice.parallel();
        const double t = machine.seconds(parallel);
        choice.record(parallel, t, 1);
        cost += t;
        best += std::min(machine.seconds(true), machine.seconds(false));
    }
    return {cost, best};
}

// On an idle machine the parallel insertion is kept; the probes of the sequential one (gaps of
// 8, 16, ... 512 calls) cost 30 % of a call each, under 1 % over 1,000 calls.
TEST(InsertionChoice, AnIdleMachineKeepsTheParallelInsertion) {
    InsertionChoice choice;
    const auto [cost, best] = run(choice, Machine{false}, 1000);
    EXPECT_LE(choice.sequential_calls(), 8);
    EXPECT_LT(cost / best, 1.01);
}

// Beside a busy process the choice moves to the sequential insertion within two calls and
// stays there: 1,000 calls cost at most 3 % more than 1,000 sequential ones (the first three
// calls and the probes of the parallel insertion, 1.7 calls' worth each). When the load goes,
// the next probe brings the parallel insertion back.
TEST(InsertionChoice, ALoadedMachineFallsBackToTheSequentialInsertionAndReturns) {
    InsertionChoice choice;
    Machine machine{false};
    run(choice, machine, 100);
    const long before = choice.sequential_calls();
    machine.loaded = true;
    const auto [cost, best] = run(choice, machine, 1000);
    EXPECT_LT(cost / best, 1.03);
    EXPECT_GE(choice.sequential_calls() - before, 980);
    machine.loaded = false;
    const long loaded_end = choice.sequential_calls();
    run(choice, machine, InsertionChoice::last_gap + 1);
    const long after = choice.sequential_calls();
    const auto [idle_cost, idle_best] = run(choice, machine, 1000);
    EXPECT_LE(choice.sequential_calls() - after, 8) << "not back to parallel";
    EXPECT_LT(idle_cost / idle_best, 1.01);
    EXPECT_LE(after - loaded_end, InsertionChoice::last_gap + 1);
}

} // namespace

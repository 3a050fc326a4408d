#pragma once
// The divergence watch of `frana run`: the bound on |v| that no sound flow of the case reaches,
// the worst node of the cloud, and the messages that name it (docs/design.md section 7).
#include <filesystem>
#include <optional>
#include <string>

#include "core/types.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "solve/FractionalStep.hpp"

namespace frana::sim {

/// The largest speed the case can reach without something being wrong: free fall over the
/// height of everything in it, the initial and wall speeds, with a wide margin. A velocity
/// above it is a diverging run, not a fast flow.
[[nodiscard]] real speed_limit(const model::ParticleCloud& cloud, const model::CaseSpec& spec);

struct Worst {
    index_t node = invalid_index;
    real speed = 0;
    bool finite = true;
};

/// The fastest moving node, or the first one whose velocity, pressure or position is not
/// finite (finite = false); invalid_index if no node moves.
[[nodiscard]] Worst worst_node(const model::ParticleCloud& cloud);

/// "node N (MATERIAL) at (x, y, z), |v| = S m/s": the worst node for a divergence message.
[[nodiscard]] std::string describe_node(const model::ParticleCloud& cloud,
                                        const model::MaterialTable& m, index_t i);

/// describe_node() of the fastest node.
[[nodiscard]] std::string fastest_node(const model::ParticleCloud& cloud,
                                       const model::MaterialTable& m);

/// What the state after a step says: that the run diverged (a node not finite or faster than
/// `limit`, a Picard iteration whose change is not finite), or a warning (Picard stopped short
/// of picard_tol), each with the worst node; neither for a sound step.
struct StepDiagnosis {
    std::optional<std::string> divergence;
    std::optional<std::string> warning;
};
[[nodiscard]] StepDiagnosis diagnose_step(const model::ParticleCloud& cloud,
                                          const model::MaterialTable& materials,
                                          const solve::StepReport& report, real limit, index_t step,
                                          real time, real picard_tol);

/// RunState::failure: "diverged at step N, t = T s: WHAT; the outputs up to t = ... are kept"
/// and the checkpoint kept, if one was written.
[[nodiscard]] std::string divergence_failure(index_t step, real time, const std::string& what,
                                             real outputs_until,
                                             const std::filesystem::path& checkpoint,
                                             std::optional<real> checkpoint_time);

} // namespace frana::sim

#pragma once
// The outputs of `frana run` as the run goes (sim/Simulation.hpp lists the files): after every
// step a probes.csv row (sim/Probes.hpp) with the envelope's update (sim/Envelope.hpp) and a
// steps.csv row (sim/step_table.hpp); at every output time the step's .vtu in the results.pvd
// series and envelope.h5 and envelope.vtu; at the end the envelope once more and the CSVs
// closed. A resumed run continues the files and the probes' and envelope's state of its
// checkpoint.
#include <filesystem>
#include <optional>

#include "io/vtk_output.hpp"
#include "mesh/TetMesh.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "sim/Envelope.hpp"
#include "sim/Probes.hpp"
#include "sim/checkpoint.hpp"
#include "sim/growing_csv.hpp"
#include "sim/step_table.hpp"

namespace frana::sim {

class Recorder {
public:
    /// The outputs in `out` of a run of `spec` (kept by reference) from `cloud`, with the
    /// georeference of a [gis] case; with `resumed`, continuing the files up to its time and
    /// the probes and envelope of that checkpoint (its cloud is not read). Throws InputError
    /// for a CSV or .pvd that cannot be read or written.
    Recorder(const model::CaseSpec& spec, const std::filesystem::path& out,
             const std::optional<io::Georeference>& georeference, const model::ParticleCloud& cloud,
             const Checkpoint* resumed);

    /// The probes and the envelope on the state after the step at `time` (at t = 0: the
    /// initial state) on the mesh it was solved on, and the probes.csv row. Returns the
    /// seconds it took.
    double record(real time, const model::ParticleCloud& cloud, const mesh::TetMesh& mesh);
    /// The output of step `step` at `time`: its .vtu (output.vtk) and the envelope files.
    /// Returns the seconds it took.
    double output(real time, index_t step, const model::ParticleCloud& cloud,
                  const mesh::TetMesh& mesh);
    /// The steps.csv row of a step.
    void write_step(const StepRecord& record);
    /// After particles were removed: the envelope finds its basal nodes again.
    void reindex(const model::ParticleCloud& cloud);
    /// At the end (also of a run that diverged): the envelope files unless the last output
    /// wrote them, and the CSVs closed under their names. Returns the seconds it took.
    double finish();

    /// Time of the last .vtu in the series (0: none).
    [[nodiscard]] real last_output_time() const;
    /// A resumed run found no earlier probes.csv or steps.csv to continue.
    [[nodiscard]] bool lost_earlier_rows() const { return lost_earlier_rows_; }
    [[nodiscard]] const ProbeSet& probes() const { return probes_; }
    [[nodiscard]] const Envelope& envelope() const { return envelope_; }
    /// The envelope's state for a checkpoint; none for a case without basal nodes.
    [[nodiscard]] std::optional<EnvelopeState> envelope_state() const;

private:
    const model::CaseSpec& spec_;
    std::filesystem::path out_;
    std::optional<io::Georeference> georeference_;
    ProbeSet probes_;
    Envelope envelope_;
    io::PvdSeries series_;
    StepTable steps_;
    GrowingCsv probes_csv_;
    GrowingCsv steps_csv_;
    bool lost_earlier_rows_ = false;
    std::optional<real> envelope_written_; ///< time of the envelope last written
};

} // namespace frana::sim

#pragma once
// The probes of a run (docs/design.md sections 5 and 7): the case's [[probe]]s evaluated on the
// state after every step, written as rows of probes.csv and summarised (min, max, final) for
// summary.json.
//
// What each kind measures, on the nodes of its material that are not isolated (a lone splash
// droplet flying outside the mesh does not move a front, raise a gauge or shift a centroid):
// - front:    the largest coordinate along `axis` (the smallest for "-x", "-y", "-z"), m;
//             NaN when the material has no such node;
// - gauge:    the highest z of the nodes within horizontal distance `radius` of (x, y), m;
//             NaN when there is none;
// - volume:   the volume of the kept tets that belong to the material,
//             mesh::kept_volume_by_material (a tet of mixed materials shares its volume
//             equally among its moving nodes), m3;
// - kinetic:  sum over the material's moving nodes of 0.5 rho V_i |v_i|^2, with V_i the nodal
//             volume and rho the material's density, J (isolated nodes have no nodal volume,
//             so their energy does not count);
// - centroid: sum V_i x_i / sum V_i over the material's nodes, m; for a body away from walls
//             this is the centroid of its mesh volume; NaN when the material has no volume;
// - force:    the force of the flow on the wall (sim/wall_force.hpp), N.
// - runup:    the highest z of a basal node within horizontal distance `width` of the segment
//             `line` whose current flow height of the probe's (water) material is > 0
//             (sim/Envelope.hpp), m; NaN when there is none.
#include <iosfwd>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/CaseSpec.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"
#include "model/ProbeSpec.hpp"
#include "sim/Envelope.hpp"

namespace frana::sim {

/// Summary of one probes.csv column over the samples so far: the smallest and largest
/// values, NaN ignored (NaN while every sample was NaN), and the last value (NaN included).
/// summary.json writes it as probes.<column> = {min, max, final}; a NaN becomes null.
struct ColumnSummary {
    std::string column;
    real min = std::numeric_limits<real>::quiet_NaN();
    real max = std::numeric_limits<real>::quiet_NaN();
    real final = std::numeric_limits<real>::quiet_NaN();
};

/// What a ProbeSet remembers between samples, for a checkpoint: the sample count, the last
/// sample (time and row) and the running min and max of each column.
struct ProbeState {
    index_t samples = 0;
    real time = 0;
    std::vector<real> row, min, max; ///< one value per column

    bool operator==(const ProbeState&) const = default; // note: NaN != NaN
};

class ProbeSet {
public:
    ProbeSet() = default;
    /// Probes with 0-based material ids into `materials`; throws std::invalid_argument for a
    /// material id out of range (the case reader has checked them).
    ProbeSet(std::vector<model::ProbeSpec> probes, const model::MaterialTable& materials);
    /// The probes of a case.
    explicit ProbeSet(const model::CaseSpec& spec) : ProbeSet(spec.probes, spec.materials) {}

    [[nodiscard]] bool empty() const { return probes_.empty(); }
    [[nodiscard]] const std::vector<model::ProbeSpec>& probes() const { return probes_; }
    /// The value columns in order, "time" not included: one per front, gauge, volume and
    /// kinetic probe (its name), three per force and centroid probe ("<name>.x/.y/.z").
    [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
    /// True if a force probe needs wall_forces() in sample().
    [[nodiscard]] bool needs_wall_forces() const { return needs_wall_forces_; }

    /// Evaluates every probe on the state after a step at `time` and updates the summaries.
    /// `materials` is the table the probes were built with; `wall_forces` is sim::wall_forces() of
    /// the same state (may be empty when needs_wall_forces() is false); throws
    /// std::invalid_argument if a force probe's wall has no entry there. `envelope` is updated
    /// on the same state (runup probes read its flow heights; without one they are NaN).
    /// Returns the row: one value per column.
    std::span<const real> sample(real time, const model::ParticleCloud& cloud,
                                 const mesh::TetMesh& mesh, const model::MaterialTable& materials,
                                 std::span<const Vec3> wall_forces,
                                 const Envelope* envelope = nullptr);

    /// Number of samples taken; time and values of the last one.
    [[nodiscard]] index_t samples() const { return samples_; }
    [[nodiscard]] real last_time() const { return time_; }
    [[nodiscard]] std::span<const real> last_row() const { return row_; }

    /// The state to checkpoint, and its restoration (a resumed run continues the summaries).
    /// restore() throws std::invalid_argument if the arrays do not have one value per column.
    [[nodiscard]] ProbeState state() const { return {samples_, time_, row_, min_, max_}; }
    void restore(const ProbeState& s);

    /// Per column, in the order of columns(). Before the first sample every value is NaN.
    [[nodiscard]] std::vector<ColumnSummary> summary() const;

    /// CSV output to a stream the caller owns (it writes a temporary file and renames it):
    /// write_header() once, "time,<column>,...", then write_row() after each sample(): the
    /// time and the values in the shortest form that reads back to the same double, "nan" for
    /// NaN. Each writes one complete line ending in '\n'.
    void write_header(std::ostream& out) const;
    void write_row(std::ostream& out) const;
    /// The same lines as strings, without the '\n'.
    [[nodiscard]] std::string header() const;
    [[nodiscard]] std::string row() const;

private:
    std::vector<model::ProbeSpec> probes_;
    std::vector<std::string> columns_;
    bool needs_wall_forces_ = false;
    bool needs_volumes_ = false;
    index_t samples_ = 0;
    real time_ = 0;
    std::vector<real> row_;
    std::vector<real> min_;
    std::vector<real> max_;
    std::vector<real> volumes_; // kept volume per material, scratch of sample()
};

} // namespace frana::sim

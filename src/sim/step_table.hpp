#pragma once
// OUT/steps.csv: one row per step, its columns in one table (name and how the value of a step
// is written), from which both the header and every row are made.
//
//   step, time, dt                  the step, the time it reached, the dt it took
//   picard, picard_change           Picard iterations and the change of the last one
//   momentum_iterations, pressure_iterations   linear iterations of the step
//   nodes, isolated                 tessellated nodes; isolated nodes after the move
//   added, removed                  particles added and removed after the step
//   pushed_out, pushed_out_terrain  particles put back onto a wall, above a sliding surface
//   basal_active, basal_slipping, basal_capped   basal unknowns, of which slipping, capped
//   advected_kept                   tets kept by the advected domain
//   remembered_kept, splash_dropped tets kept by the last mesh's edges, dropped as a splash
//   volume_remeshed, volume_moved   kept mesh volume before and after the move, m3
//   volume.<material>               kept mesh volume of each material after the move, m3
//   solver.<material>, remesh.<material>   the step's change of the material's volume, m3, by
//                                   the solver and by the remeshing (sim/volume_ledger.hpp)
//   flying.<material>               volume the material's isolated particles carry, m3
//   outflow.<material>              volume of the material that left the domain so far, m3
//   added.<material>, removed.<material>   particles of the material added and removed
//   t_mesh, t_assembly, t_solve, t_output   seconds of the step's stages
#include <functional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "model/Material.hpp"
#include "sim/move_particles.hpp"
#include "sim/volume_ledger.hpp"
#include "solve/FractionalStep.hpp"

namespace frana::sim {

/// What steps.csv says of a step.
struct StepRecord {
    index_t step = 0;
    real time = 0;
    real dt = 0; ///< the step's (clipped to the end time, halved on retries)
    solve::StepReport report;
    MoveReport moved; ///< the move after the step (sim/move_particles.hpp)
    index_t nodes = 0;
    index_t isolated = 0;
    index_t added = 0;
    index_t removed = 0;
    index_t advected_kept = 0;
    index_t remembered_kept = 0;
    index_t splash_dropped = 0;
    real volume_remeshed = 0;
    real volume_moved = 0;
    std::vector<real> volumes;  ///< per material
    std::vector<real> remeshed; ///< per material, kept mesh volume before the move
    LedgerStep ledger;          ///< the step's solver and remesh parts, flying volume
    std::vector<real> outflow;  ///< per material, so far
    std::vector<index_t> added_by_material;
    std::vector<index_t> removed_by_material;
    double t_mesh = 0;
    double t_output = 0;
};

class StepTable {
public:
    /// The columns for the case's materials (one column of each per-material quantity each).
    explicit StepTable(const model::MaterialTable& materials);

    /// "step,time,dt,...": the names of the columns.
    [[nodiscard]] std::string header() const;
    /// The values of `record`, in the order of header(). Its per-material vectors have one value
    /// per material of the table.
    [[nodiscard]] std::string row(const StepRecord& record) const;

    struct Column {
        std::string name;
        std::function<std::string(const StepRecord&)> format;
    };
    [[nodiscard]] const std::vector<Column>& columns() const { return columns_; }

private:
    std::vector<Column> columns_;
};

} // namespace frana::sim

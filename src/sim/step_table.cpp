#include "sim/step_table.hpp"

#include <cstddef>
#include <utility>

#include <fmt/format.h>

namespace frana::sim {

namespace {

using Column = StepTable::Column;

/// The value of a field of the record, or of its solver's report.
template <typename T>
auto field(T StepRecord::*member) {
    return [member](const StepRecord& r) { return r.*member; };
}
template <typename T>
auto reported(T solve::StepReport::*member) {
    return [member](const StepRecord& r) { return r.report.*member; };
}
template <typename T>
auto moved(T MoveReport::*member) {
    return [member](const StepRecord& r) { return r.moved.*member; };
}

/// A count, in full.
template <typename Get>
Column count(std::string name, Get get) {
    return {std::move(name), [get](const StepRecord& r) { return fmt::format("{}", get(r)); }};
}

/// A number with `digits` significant digits, fixed or with an exponent ("{:.9g}").
template <typename Get>
Column number(std::string name, int digits, Get get) {
    return {std::move(name),
            [get, digits](const StepRecord& r) { return fmt::format("{:.{}g}", get(r), digits); }};
}

} // namespace

StepTable::StepTable(const model::MaterialTable& materials) {
    using solve::StepReport;
    columns_ = {
        count("step", field(&StepRecord::step)),
        number("time", 9, field(&StepRecord::time)),
        number("dt", 6, field(&StepRecord::dt)),
        count("picard", reported(&StepReport::picard_iterations)),
        number("picard_change", 3, reported(&StepReport::picard_change)),
        count("momentum_iterations", reported(&StepReport::momentum_iterations)),
        count("pressure_iterations", reported(&StepReport::pressure_iterations)),
        count("nodes", field(&StepRecord::nodes)),
        count("isolated", field(&StepRecord::isolated)),
        count("added", field(&StepRecord::added)),
        count("removed", field(&StepRecord::removed)),
        count("pushed_out", moved(&MoveReport::pushed_out_of_walls)),
        count("pushed_out_terrain", moved(&MoveReport::pushed_out_of_surfaces)),
        count("basal_active", reported(&StepReport::basal_nodes)),
        count("basal_slipping", reported(&StepReport::slipping_nodes)),
        count("basal_capped", reported(&StepReport::capped_nodes)),
        count("advected_kept", field(&StepRecord::advected_kept)),
        count("remembered_kept", field(&StepRecord::remembered_kept)),
        count("splash_dropped", field(&StepRecord::splash_dropped)),
        number("volume_remeshed", 9, field(&StepRecord::volume_remeshed)),
        number("volume_moved", 9, field(&StepRecord::volume_moved)),
    };
    for (index_t k = 0; k < materials.size(); ++k)
        columns_.push_back(number("volume." + materials[k].name, 9, [k](const StepRecord& r) {
            return r.volumes.at(static_cast<std::size_t>(k));
        }));
    // The ledger's columns, one group per material.
    for (index_t k = 0; k < materials.size(); ++k) {
        const auto u = static_cast<std::size_t>(k);
        const std::string& name = materials[k].name;
        columns_.push_back(number("solver." + name, 6,
                                  [u](const StepRecord& r) { return r.ledger.solver.at(u); }));
        columns_.push_back(number("remesh." + name, 6,
                                  [u](const StepRecord& r) { return r.ledger.remesh.at(u); }));
        columns_.push_back(number("flying." + name, 6,
                                  [u](const StepRecord& r) { return r.ledger.flying.at(u); }));
        columns_.push_back(
            number("outflow." + name, 6, [u](const StepRecord& r) { return r.outflow.at(u); }));
        columns_.push_back(
            count("added." + name, [u](const StepRecord& r) { return r.added_by_material.at(u); }));
        columns_.push_back(count("removed." + name,
                                 [u](const StepRecord& r) { return r.removed_by_material.at(u); }));
    }
    columns_.push_back(number("t_mesh", 4, field(&StepRecord::t_mesh)));
    columns_.push_back(number("t_assembly", 4, reported(&StepReport::assembly_seconds)));
    columns_.push_back(number("t_solve", 4, reported(&StepReport::solve_seconds)));
    columns_.push_back(number("t_output", 4, field(&StepRecord::t_output)));
}

std::string StepTable::header() const {
    std::string line;
    for (std::size_t i = 0; i < columns_.size(); ++i) {
        if (i > 0) line += ',';
        line += columns_[i].name;
    }
    return line;
}

std::string StepTable::row(const StepRecord& record) const {
    std::string line;
    for (std::size_t i = 0; i < columns_.size(); ++i) {
        if (i > 0) line += ',';
        line += columns_[i].format(record);
    }
    return line;
}

} // namespace frana::sim

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "model/Material.hpp"
#include "sim/step_table.hpp"

namespace {

using frana::real;
using frana::sim::StepRecord;
using frana::sim::StepTable;

frana::model::MaterialTable materials(std::initializer_list<const char*> names) {
    frana::model::MaterialTable t;
    for (const char* name : names) {
        frana::model::Material m;
        m.name = name;
        t.add(m);
    }
    return t;
}

StepRecord example() {
    StepRecord r;
    r.step = 1234;
    r.time = 0.123456789012;
    r.dt = 1.0 / 3000;
    r.report.picard_iterations = 7;
    r.report.picard_change = 1.23456e-5;
    r.report.momentum_iterations = 41;
    r.report.pressure_iterations = 13;
    r.moved.pushed_out_of_walls = 5;
    r.moved.pushed_out_of_surfaces = 6;
    r.report.basal_nodes = 700;
    r.report.slipping_nodes = 650;
    r.report.capped_nodes = 2;
    r.report.assembly_seconds = 0.0123456;
    r.report.solve_seconds = 1.5e-7;
    r.nodes = 98765;
    r.isolated = 3;
    r.added = 11;
    r.removed = 12;
    r.advected_kept = 4;
    r.remembered_kept = 6;
    r.splash_dropped = 1;
    r.volume_remeshed = 1.0 / 7;
    r.volume_moved = 2.0 / 7;
    r.volumes = {1e-3 / 3, std::numeric_limits<real>::quiet_NaN()};
    r.ledger.solver = {-1e-9 / 3, 2e-7};
    r.ledger.remesh = {4e-6 / 7, -1.0};
    r.ledger.flying = {0, 1e-5 / 9};
    r.outflow = {0.25, 0};
    r.added_by_material = {3, 8};
    r.removed_by_material = {12, 0};
    r.t_mesh = 12345.678;
    r.t_output = 0;
    return r;
}

// The columns, their order and names: those steps.csv has always had, with the ledger's group
// of each material before the timings.
TEST(StepTable, HeaderIsTheColumnsOfStepsCsv) {
    EXPECT_EQ(StepTable(materials({"water", "mud"})).header(),
              "step,time,dt,picard,picard_change,momentum_iterations,pressure_iterations,nodes,"
              "isolated,added,removed,pushed_out,pushed_out_terrain,basal_active,basal_slipping,"
              "basal_capped,advected_kept,remembered_kept,splash_dropped,volume_remeshed,volume_moved,volume.water,volume.mud,"
              "solver.water,remesh.water,flying.water,outflow.water,added.water,removed.water,"
              "solver.mud,remesh.mud,flying.mud,outflow.mud,added.mud,removed.mud,"
              "t_mesh,t_assembly,t_solve,t_output");
}

// A row is what the one format string of the steps.csv row made of the same values.
TEST(StepTable, RowHasTheNumberFormatsOfStepsCsv) {
    const StepRecord r = example();
    std::string expected = fmt::format(
        "{},{:.9g},{:.6g},{},{:.3g},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.step, r.time, r.dt,
        r.report.picard_iterations, r.report.picard_change, r.report.momentum_iterations,
        r.report.pressure_iterations, r.nodes, r.isolated, r.added, r.removed,
        r.moved.pushed_out_of_walls, r.moved.pushed_out_of_surfaces, r.report.basal_nodes,
        r.report.slipping_nodes, r.report.capped_nodes, r.advected_kept,
        r.remembered_kept, r.splash_dropped);
    expected += fmt::format(",{:.9g},{:.9g}", r.volume_remeshed, r.volume_moved);
    for (real v : r.volumes) expected += fmt::format(",{:.9g}", v);
    for (std::size_t m = 0; m < 2; ++m)
        expected += fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g},{},{}", r.ledger.solver[m],
                                r.ledger.remesh[m], r.ledger.flying[m], r.outflow[m],
                                r.added_by_material[m], r.removed_by_material[m]);
    expected += fmt::format(",{:.4g},{:.4g},{:.4g},{:.4g}", r.t_mesh, r.report.assembly_seconds,
                            r.report.solve_seconds, r.t_output);
    EXPECT_EQ(StepTable(materials({"water", "mud"})).row(r), expected);
}

// Header and row come from the same columns: as many fields in each, for any materials.
TEST(StepTable, RowHasAFieldPerHeaderColumn) {
    for (const auto& m : {materials({}), materials({"a"}), materials({"a", "b", "c"})}) {
        StepRecord r = example();
        const auto n = static_cast<std::size_t>(m.size());
        r.volumes.assign(n, 0.5);
        r.ledger.solver.assign(n, 0.1);
        r.ledger.remesh.assign(n, 0.2);
        r.ledger.flying.assign(n, 0.3);
        r.outflow.assign(n, 0.4);
        r.added_by_material.assign(n, 1);
        r.removed_by_material.assign(n, 2);
        const StepTable table(m);
        const std::string header = table.header(), row = table.row(r);
        EXPECT_EQ(std::count(header.begin(), header.end(), ','),
                  std::count(row.begin(), row.end(), ','))
            << header << "\n"
            << row;
        EXPECT_EQ(table.columns().size(), 25 + 7 * n);
    }
}

} // namespace

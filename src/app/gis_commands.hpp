#pragma once
// `frana info | prepare | run` on a case with a [gis] section (docs/design.md section 6).
#include <filesystem>

#include "app/commands.hpp"
#include "io/vtk_output.hpp"
#include "model/CaseSpec.hpp"
#include "sim/initial_state.hpp"

namespace frana::app {

/// Node counts, volumes per body, the grid and the CRS, without writing anything.
int gis_info(const model::CaseSpec& spec, const CommonOptions& options);

/// Runs the GIS pipeline and writes OUT/initial.vtu, OUT/case.h5 (particles, basal and wall
/// nodes, origin, CRS, the height fields, the bodies, the observations), OUT/prepare.json and
/// OUT/releases.geojson, OUT/reservoirs.geojson. Every input error is raised before the first
/// file is written; each file is written atomically.
int gis_prepare(const model::CaseSpec& spec, const std::filesystem::path& out,
                const CommonOptions& options);

/// What `frana run` needs of a [gis] case: the case with its [[basal]] surface = "gis" entry on
/// the prepared sliding surface (a model::HeightFieldSurface, the slip laws kept), the prepared
/// nodes, the solids and the mesher, and the georeference for the run's VTK files.
struct GisRunState {
    sim::InitialState state;
    io::Georeference georeference;
};

/// Prepares the case into OUT as gis_prepare does, then returns its state for sim::Simulation.
/// Throws InputError, before writing anything, if the case has no [[basal]] surface = "gis"
/// (the slip laws live there), more than one, or another kind of [[basal]] surface.
GisRunState gis_run_state(model::CaseSpec spec, const std::filesystem::path& out, int threads);

} // namespace frana::app

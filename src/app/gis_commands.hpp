#pragma once
// `frana info | prepare | run` on a case with a [gis] section (DESIGN.md section 6).
#include <filesystem>

#include "app/commands.hpp"
#include "model/CaseSpec.hpp"

namespace frana::app {

/// Node counts, volumes per body, the grid and the CRS, without writing anything.
int gis_info(const model::CaseSpec& spec, const CommonOptions& options);

/// Runs the GIS pipeline and writes OUT/initial.vtu, OUT/case.h5 (particles, basal and wall
/// nodes, origin, CRS, the height fields, the bodies, the observations), OUT/prepare.json and
/// OUT/releases.geojson, OUT/reservoirs.geojson. Every input error is raised before the first
/// file is written; each file is written atomically.
int gis_prepare(const model::CaseSpec& spec, const std::filesystem::path& out,
                const CommonOptions& options);

/// Prepares as gis_prepare, then stops: the solver has no sliding surfaces yet. Throws
/// InputError saying so.
int gis_run(const model::CaseSpec& spec, const std::filesystem::path& out,
            const CommonOptions& options);

} // namespace frana::app

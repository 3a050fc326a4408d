#pragma once
// `frana post OUT`: from OUT/envelope.h5 (and OUT/case.h5: the terrain and observations of a
// [gis] case, the release of any case) to OUT/post/: GeoTIFF maps, GeoJSON run-up line, initial
// shoreline and deposit outline, the run-up profile, metrics.json against the observations,
// PNG maps and plots, and report.md (docs/postprocess.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace frana::post {

struct PostOptions {
    std::filesystem::path out;       ///< the output folder of frana run
    std::filesystem::path trimline;  ///< observed trimline (any OGR vector file); empty:
                                     ///< the case's [gis.observations] trimline
    std::filesystem::path deposit;   ///< observed deposit outline; empty: the case's
    std::optional<double> threshold; ///< deposit outline thickness, m; default 0.5 h
    bool maps = true;                ///< draw the PNGs (when gnuplot is there)
};

struct PostResult {
    std::filesystem::path folder; ///< OUT/post
    std::vector<std::filesystem::path> files;
    std::vector<std::string> warnings;
    std::vector<std::string> summary; ///< a few lines for the terminal
};

/// The default deposit threshold as a fraction of h: half a particle layer (docs/postprocess.md).
inline constexpr double default_threshold_fraction = 0.5;

/// Checks every input (the folder, envelope.h5, case.h5, the vector files, the threshold)
/// before writing anything, then writes OUT/post/. Throws InputError "WHERE: problem
/// (expected ...)" for bad input.
[[nodiscard]] PostResult postprocess(const PostOptions& options);

} // namespace frana::post

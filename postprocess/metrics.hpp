#pragma once
// Scores of a run against field observations (docs/postprocess.md): the run-up line against a
// trimline, the deposit outline against a mapped deposit, cell scores of the impact area, and
// the relative error of scalar figures.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "postprocess/geometry.hpp"

namespace frana::post {

/// Simulated line vs observed line, sampled every `step` along each (horizontal distances, m).
struct LineMetrics {
    double step = 0;
    std::size_t observed_samples = 0, simulated_samples = 0;
    double observed_length = 0, simulated_length = 0;
    double mean_observed_to_simulated = 0, max_observed_to_simulated = 0;
    double mean_simulated_to_observed = 0, max_simulated_to_observed = 0;
    double symmetric_mean = 0; ///< mean of the two means
    /// Run-up elevation error along the observed line: at each observed sample, the elevation
    /// of the nearest point of the simulated line minus the observed elevation (the line's own
    /// z where it has one, else the ground there), m.
    double elevation_error_mean = 0, elevation_error_rms = 0, elevation_error_max_abs = 0;
};
[[nodiscard]] LineMetrics compare_lines(const Lines& simulated, const Lines& observed, double step,
                                        const Raster& ground);

/// The main flow direction and the runout measured along it (docs/postprocess.md):
/// with release points, d = the unit vector from the release's centroid to the simulated
/// deposit's centroid, runout = the farthest deposit point along d minus the rearmost release
/// point along d; without, d = the major principal axis of the simulated deposit area and
/// runout = the deposit's extent along d. Lateral spread = the extent across d.
struct Runout {
    std::array<double, 2> direction{1, 0};
    bool from_release = false;
    double length = 0, lateral = 0;
};
[[nodiscard]] std::array<double, 2> flow_direction(const Polygons& simulated,
                                                   const std::vector<Point>& release,
                                                   bool* from_release = nullptr);
[[nodiscard]] Runout runout(const Polygons& deposit, const std::vector<Point>& release,
                            const std::array<double, 2>& direction);

struct DepositMetrics {
    double simulated_area = 0, observed_area = 0, intersection = 0, union_area = 0;
    double iou = 0, area_ratio = 0;             ///< area_ratio = simulated / observed
    Runout simulated, observed;                 ///< along the same direction
    double runout_error = 0, lateral_error = 0; ///< simulated - observed, m
};
[[nodiscard]] DepositMetrics compare_deposits(const Polygons& simulated, const Polygons& observed,
                                              const std::vector<Point>& release);

/// Contingency scores of two masks on the same grid (1 = impacted, 0 = not, NaN = ignored).
struct CellScores {
    std::size_t hits = 0, misses = 0, false_alarms = 0, correct_negatives = 0;
    double critical_success_index = 0; ///< hits / (hits + misses + false alarms)
    double hit_rate = 0;               ///< hits / (hits + misses)
    double false_alarm_ratio = 0;      ///< false alarms / (hits + false alarms)
};
[[nodiscard]] CellScores impact_scores(const Raster& simulated, const Raster& observed);

/// A scalar figure: relative_error = (simulated - observed) / observed.
struct ScalarMetric {
    std::string name;
    double observed = 0, simulated = 0, relative_error = 0;
};

} // namespace frana::post

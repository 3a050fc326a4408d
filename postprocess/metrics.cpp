#include "postprocess/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace frana::post {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct Stats {
    double mean = nan, max = nan;
};
Stats stats(const std::vector<double>& v) {
    Stats s;
    double sum = 0;
    std::size_t n = 0;
    for (const double x : v)
        if (std::isfinite(x)) {
            sum += x;
            s.max = n == 0 ? x : std::max(s.max, x);
            ++n;
        }
    if (n > 0) s.mean = sum / static_cast<double>(n);
    return s;
}

std::vector<Point> points_of(const std::vector<Sample>& samples) {
    std::vector<Point> p;
    p.reserve(samples.size());
    for (const Sample& s : samples) p.push_back(s.p);
    return p;
}

/// Area moments of the polygons (Green's theorem): area, centroid and the second moments
/// about the centroid.
struct Moments {
    double a = 0, cx = 0, cy = 0, ixx = 0, iyy = 0, ixy = 0;
};
Moments moments(const Polygons& polygons) {
    double a = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    const auto add_ring = [&](const Ring& r, double sign) {
        // Orientation-independent: each ring counts with the sign of its own area times `sign`.
        double ra = 0;
        for (std::size_t k = 1; k < r.size(); ++k) ra += r[k - 1].x * r[k].y - r[k].x * r[k - 1].y;
        const double o = (ra >= 0 ? 1.0 : -1.0) * sign;
        for (std::size_t k = 1; k < r.size(); ++k) {
            const double x0 = r[k - 1].x, y0 = r[k - 1].y, x1 = r[k].x, y1 = r[k].y;
            const double c = (x0 * y1 - x1 * y0) * o;
            a += c / 2;
            sx += (x0 + x1) * c / 6;
            sy += (y0 + y1) * c / 6;
            sxx += (x0 * x0 + x0 * x1 + x1 * x1) * c / 12;
            syy += (y0 * y0 + y0 * y1 + y1 * y1) * c / 12;
            sxy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * c / 24;
        }
    };
    for (const Polygon& p : polygons) {
        add_ring(p.outer, 1);
        for (const Ring& h : p.holes) add_ring(h, -1);
    }
    Moments m;
    m.a = a;
    if (a <= 0) return m;
    m.cx = sx / a;
    m.cy = sy / a;
    m.ixx = sxx - a * m.cx * m.cx;
    m.iyy = syy - a * m.cy * m.cy;
    m.ixy = sxy - a * m.cx * m.cy;
    return m;
}

} // namespace

LineMetrics compare_lines(const Lines& simulated, const Lines& observed, double step,
                          const Raster& ground) {
    LineMetrics m;
    m.step = step;
    m.observed_length = length(observed);
    m.simulated_length = length(simulated);
    const std::vector<Sample> obs = resample(observed, step);
    const std::vector<Sample> sim = resample(simulated, step);
    m.observed_samples = obs.size();
    m.simulated_samples = sim.size();
    const Stats to_sim = stats(distances(points_of(obs), simulated));
    const Stats to_obs = stats(distances(points_of(sim), observed));
    m.mean_observed_to_simulated = to_sim.mean;
    m.max_observed_to_simulated = to_sim.max;
    m.mean_simulated_to_observed = to_obs.mean;
    m.max_simulated_to_observed = to_obs.max;
    m.symmetric_mean = 0.5 * (to_sim.mean + to_obs.mean);

    double sum = 0, sum2 = 0, max_abs = 0;
    std::size_t n = 0;
    for (const Sample& s : obs) {
        const double z_obs = std::isfinite(s.p.z) ? s.p.z : sample(ground, s.p.x, s.p.y);
        const double z_sim = simulated.empty() ? nan : nearest_point(simulated, s.p).z;
        const double e = z_sim - z_obs;
        if (!std::isfinite(e)) continue;
        sum += e;
        sum2 += e * e;
        max_abs = std::max(max_abs, std::abs(e));
        ++n;
    }
    m.elevation_error_mean = n > 0 ? sum / static_cast<double>(n) : nan;
    m.elevation_error_rms = n > 0 ? std::sqrt(sum2 / static_cast<double>(n)) : nan;
    m.elevation_error_max_abs = n > 0 ? max_abs : nan;
    return m;
}

std::array<double, 2> flow_direction(const Polygons& simulated, const std::vector<Point>& release,
                                     bool* from_release) {
    const Moments m = moments(simulated);
    if (from_release != nullptr) *from_release = false;
    if (m.a <= 0) return {1, 0};
    if (!release.empty()) {
        double rx = 0, ry = 0;
        for (const Point& p : release) {
            rx += p.x;
            ry += p.y;
        }
        rx /= static_cast<double>(release.size());
        ry /= static_cast<double>(release.size());
        const double dx = m.cx - rx, dy = m.cy - ry, d = std::hypot(dx, dy);
        if (d > 1e-9 * std::sqrt(m.a)) {
            if (from_release != nullptr) *from_release = true;
            return {dx / d, dy / d};
        }
    }
    // The major principal axis: the eigenvector of the largest eigenvalue of the second moments.
    const double angle = 0.5 * std::atan2(2 * m.ixy, m.ixx - m.iyy);
    return {std::cos(angle), std::sin(angle)};
}

Runout runout(const Polygons& deposit, const std::vector<Point>& release,
              const std::array<double, 2>& d) {
    Runout r;
    r.direction = d;
    r.from_release = !release.empty();
    double along_max = -std::numeric_limits<double>::infinity(), along_min = -along_max;
    double across_max = along_max, across_min = along_min;
    for (const Polygon& p : deposit)
        for (const Point& q : p.outer) {
            const double a = q.x * d[0] + q.y * d[1], c = -q.x * d[1] + q.y * d[0];
            along_max = std::max(along_max, a);
            along_min = std::min(along_min, a);
            across_max = std::max(across_max, c);
            across_min = std::min(across_min, c);
        }
    if (!std::isfinite(along_max)) return r;
    r.lateral = across_max - across_min;
    if (release.empty()) {
        r.length = along_max - along_min;
        return r;
    }
    double rear = std::numeric_limits<double>::infinity();
    for (const Point& q : release) rear = std::min(rear, q.x * d[0] + q.y * d[1]);
    r.length = along_max - rear;
    return r;
}

DepositMetrics compare_deposits(const Polygons& simulated, const Polygons& observed,
                                const std::vector<Point>& release) {
    DepositMetrics m;
    const Overlap o = overlap(simulated, observed);
    m.simulated_area = o.a;
    m.observed_area = o.b;
    m.intersection = o.intersection;
    m.union_area = o.union_area;
    m.iou = o.union_area > 0 ? o.intersection / o.union_area : nan;
    m.area_ratio = o.b > 0 ? o.a / o.b : nan;
    const std::array<double, 2> d =
        flow_direction(simulated.empty() ? observed : simulated, release);
    m.simulated = runout(simulated, release, d);
    m.observed = runout(observed, release, d);
    m.runout_error = m.simulated.length - m.observed.length;
    m.lateral_error = m.simulated.lateral - m.observed.lateral;
    return m;
}

CellScores impact_scores(const Raster& simulated, const Raster& observed) {
    CellScores s;
    const std::size_t n = std::min(simulated.v.size(), observed.v.size());
    for (std::size_t c = 0; c < n; ++c) {
        const double a = simulated.v[c], b = observed.v[c];
        if (!std::isfinite(a) || !std::isfinite(b)) continue;
        const bool sim = a > 0.5, obs = b > 0.5;
        if (sim && obs)
            ++s.hits;
        else if (obs)
            ++s.misses;
        else if (sim)
            ++s.false_alarms;
        else
            ++s.correct_negatives;
    }
    const auto ratio = [](std::size_t num, std::size_t den) {
        return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : nan;
    };
    s.critical_success_index = ratio(s.hits, s.hits + s.misses + s.false_alarms);
    s.hit_rate = ratio(s.hits, s.hits + s.misses);
    s.false_alarm_ratio = ratio(s.false_alarms, s.hits + s.false_alarms);
    return s;
}

} // namespace frana::post

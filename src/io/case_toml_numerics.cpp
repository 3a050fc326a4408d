// [time], [output] and [numerics] of the case file.
#include "io/case_toml_sections.hpp"

#include <limits>

#include <fmt/format.h>

namespace frana::io::case_toml {

/// `check_dt_max`: false when [resolution] entries may set dt or dt_max; the pair is then
/// checked per resolution (check_resolutions).
model::TimeSpec read_time(const Table& t, bool check_dt_max) {
    t.allow_only({"end", "dt", "adaptive", "courant", "dt_max", "retries"});
    model::TimeSpec time;
    t.read("end", positive, time.end);
    t.read("dt", positive, time.dt);
    t.read("adaptive", time.adaptive);
    t.read("courant", {.lo = 0, .hi = 1, .lo_open = true}, time.courant);
    t.read("dt_max", positive, time.dt_max);
    t.read("retries", 0, 20, time.retries);
    if (check_dt_max && time.dt_max < time.dt)
        fail_dt_max_below_dt(t.reader(), time.dt_max, t.has("dt_max"), time.dt);
    return time;
}

model::OutputSpec read_output(const Table& t) {
    t.allow_only({"every", "vtk", "checkpoint_every"});
    model::OutputSpec out;
    t.read("every", positive, out.every);
    t.read("vtk", out.vtk);
    t.read("checkpoint_every", non_negative, out.checkpoint_every);
    return out;
}

model::NumericsSpec read_numerics(const Table& t, real gis_spacing) {
    t.allow_only({"spacing",
                  "alpha",
                  "picard_tol",
                  "picard_max",
                  "N",
                  "N_slip",
                  "penalty",
                  "basal_convection",
                  "scheme",
                  "solver",
                  "remesh_beta",
                  "sliver_fraction",
                  "r_min",
                  "r_max",
                  "r_min_surface",
                  "node_budget",
                  "volume_control",
                  "tessellation_margin",
                  "stabilisation",
                  "extrapolate",
                  "advected_alpha",
                  "memory_alpha",
                  "drop_splash",
                  "volume_relaxation",
                  "surface_release",
                  "free_surface"});
    model::NumericsSpec num;
    // Left at 0 when absent: [gis] or [resolution] may give it (settled in read_case).
    t.read("spacing", positive, num.spacing);
    if (gis_spacing > 0 && num.spacing > 0 && num.spacing != gis_spacing)
        t.fail("spacing", fmt::format("{} differs from gis.spacing = {}", num.spacing, gis_spacing),
               "the same spacing as gis.spacing, or no numerics.spacing");
    t.read("alpha", {.lo = 1, .lo_open = true}, num.alpha);
    t.read("picard_tol", {.lo = 0, .hi = 1, .lo_open = true, .hi_open = true}, num.picard_tol);
    t.read("picard_max", 1, std::numeric_limits<int>::max(), num.picard_max);
    t.read("N", positive, num.N);
    t.read("N_slip", positive, num.N_slip);
    t.read("penalty", positive, num.penalty);
    t.read("basal_convection", num.basal_convection);
    t.read("extrapolate", num.extrapolate);
    if (const auto* n = t.get("scheme"))
        num.scheme = t.reader().choice(*n, t.key("scheme"),
                                       {"fractional_step", "fractional_step_seed", "monolithic"});
    if (t.has("solver")) num.solver = t.required_name("solver");
    t.read("stabilisation", non_negative, num.stabilisation);
    t.read("remesh_beta", non_negative, num.remesh_beta);
    t.read("sliver_fraction", {.lo = 0, .hi = 0.5, .hi_open = true}, num.sliver_fraction);
    t.read("r_min", {.lo = 0, .hi = 1, .lo_open = true, .hi_open = true}, num.r_min);
    t.read("r_max", {.lo = 1, .lo_open = true}, num.r_max);
    num.r_min_surface = num.r_min;
    t.read("r_min_surface", {.lo = 0, .hi = 1, .lo_open = true, .hi_open = true},
           num.r_min_surface);
    t.read("node_budget", num.node_budget);
    t.read("volume_control", num.volume_control);
    t.read("tessellation_margin", {.lo = 1}, num.tessellation_margin);
    t.read("advected_alpha", non_negative, num.advected_alpha);
    if (num.advected_alpha > 0 && num.advected_alpha < num.alpha)
        t.fail("advected_alpha",
               fmt::format("{} is below numerics.alpha = {}", num.advected_alpha, num.alpha),
               "0 (off) or a number >= numerics.alpha");
    t.read("memory_alpha", non_negative, num.memory_alpha);
    if (num.memory_alpha > 0 && num.memory_alpha < num.alpha)
        t.fail("memory_alpha",
               fmt::format("{} is below numerics.alpha = {}", num.memory_alpha, num.alpha),
               "0 (off) or a number >= numerics.alpha");
    t.read("drop_splash", num.drop_splash);
    t.read("volume_relaxation", non_negative, num.volume_relaxation);
    if (num.volume_relaxation > 0 && num.volume_relaxation < 1)
        t.fail("volume_relaxation", fmt::format("{} is below one step", num.volume_relaxation),
               "0 (off) or a number of steps >= 1");
    t.read("surface_release", {.lo = 1}, num.surface_release);
    if (const auto* n = t.get("free_surface"))
        num.free_surface = t.reader().choice(*n, t.key("free_surface"), {"strong", "weak"});
    if (num.r_min_surface > num.r_min)
        t.fail("r_min_surface",
               fmt::format("{} is above numerics.r_min = {}", num.r_min_surface, num.r_min),
               "a number in (0, numerics.r_min]");
    if (num.r_max <= num.r_min)
        t.fail("r_max", fmt::format("{} is not above numerics.r_min = {}", num.r_max, num.r_min),
               "a number > numerics.r_min");
    return num;
}

} // namespace frana::io::case_toml

// Whole PFEM steps of a 3D dam break with ~100k nodes (docs/design.md section 9): microseconds per
// node-step, split into tessellation (remesh: Delaunay, alpha shape, boundary), assembly,
// linear solves and the rest (add/remove particles, bookkeeping), at 1 and 2 threads.
// Usage: frana_bench_step [steps = 20] [spacing = 0.01] [threads = 1,2] [pressure tolerance, 0:
// the default] [materials = 1; 2: the lower half of the column tagged as a second material]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "core/Stopwatch.hpp"
#include "core/memory.hpp"
#include "core/parallel.hpp"
#include "mesh/Mesher.hpp"
#include "mesh/add_remove.hpp"
#include "model/seeding.hpp"
#include "sim/Simulation.hpp"
#include "sim/move_particles.hpp"
#include "solve/FractionalStep.hpp"

namespace {
using namespace frana;

/// The column; with two materials its lower half is a second material of the same properties
/// under another name: the same flow, so the difference in cost is the per-node tags' (mixed
/// elements, per-material laws and bookkeeping).
model::CaseSpec dam_break(real h, int materials) {
    model::CaseSpec spec;
    spec.info.name = "bench_dam_break";
    spec.numerics.spacing = h;
    spec.time.dt = 5e-4;
    spec.materials.add({.name = "water", .density = 1000, .viscosity = 1e-3});
    if (materials > 1) spec.materials.add({.name = "water_b", .density = 1000, .viscosity = 1e-3});
    model::Wall tank;
    tank.geometry = model::BoxWall{model::Box{Vec3::Zero(), Vec3(1.6, 0.35, 1.0)}, true};
    spec.walls.push_back(tank);
    const real split = materials > 1 ? 0.4 : 0.0;
    if (materials > 1) {
        model::Block lower;
        lower.material = 1;
        lower.shape = model::Box{Vec3::Zero(), Vec3(0.35, 0.35, split)};
        lower.lattice = model::Lattice::jittered;
        spec.blocks.push_back(lower);
    }
    model::Block water;
    water.material = 0;
    water.shape = model::Box{Vec3(0, 0, split), Vec3(0.35, 0.35, 0.8)};
    water.lattice = model::Lattice::jittered;
    spec.blocks.push_back(water);
    return spec;
}

/// CPU seconds of the whole process (all threads).
double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void run(int threads, int steps, real h, real pressure_tolerance, int materials) {
    const ThreadLimit limit(threads);
    omp_set_num_threads(threads);
    const model::CaseSpec spec = dam_break(h, materials);
    model::ParticleCloud cloud = model::seed_particles(spec);
    const model::Solids solids = model::case_solids(spec);
    mesh::Mesher mesher(mesh::mesher_params(spec.numerics, threads));
    solve::FractionalStepParams params = sim::fractional_step_params(spec);
    if (pressure_tolerance > 0) params.pressure.relative_tolerance = pressure_tolerance;
    solve::FractionalStep scheme(params, spec.materials, spec.walls);
    const mesh::AddRemoveParams ar{h,
                                   spec.numerics.r_min,
                                   spec.numerics.r_max,
                                   spec.numerics.r_min_surface,
                                   spec.numerics.node_budget,
                                   {}};
    scheme.initial_pressure(cloud, mesher.remesh(cloud, solids));

    double mesh_s = 0, assembly_s = 0, solve_s = 0, other_s = 0, node_steps = 0;
    double momentum_s = 0, setup_s = 0, iterations_s = 0;
    mesh::MesherTimings stages; // summed over the steps
    int picard = 0, momentum_it = 0, pressure_it = 0;
    const Stopwatch total;
    const double cpu0 = cpu_seconds();
    for (int s = 0; s < steps; ++s) {
        Stopwatch c;
        const mesh::TetMesh& m = mesher.remesh(cloud, solids);
        mesh_s += c.seconds();
        stages.select += mesher.timings().select;
        stages.tessellation += mesher.timings().tessellation;
        stages.alpha_shape += mesher.timings().alpha_shape;
        stages.boundary += mesher.timings().boundary;
        const auto r = scheme.advance(cloud, m, {params.dt, {}});
        assembly_s += r.assembly_seconds;
        solve_s += r.solve_seconds;
        momentum_s += r.momentum_seconds;
        setup_s += r.pressure_setup_seconds;
        iterations_s += r.pressure_solve_seconds;
        picard += r.picard_iterations;
        momentum_it += r.momentum_iterations;
        pressure_it += r.pressure_iterations;
        c.restart();
        sim::move_particles(cloud, m, solids, params.dt, params.gravity);
        mesh::add_remove_particles(cloud, m, solids, ar);
        other_s += c.seconds();
        node_steps += m.tessellated_nodes;
    }
    const double wall = total.seconds();
    const double cpu = cpu_seconds() - cpu0;
    const double rest = wall - mesh_s - assembly_s - solve_s;
    const auto us = [&](double seconds) { return 1e6 * seconds / node_steps; };
    std::printf("%d thread%s, %d steps, %.0f nodes per step: %.1f us per node-step = "
                "tessellation %.1f + assembly %.1f + solves %.1f + other %.1f "
                "(Picard %.1f per step; momentum %.0f and pressure %.0f iterations per step; "
                "CPU %.1f us per node-step)\n",
                threads, threads > 1 ? "s" : "", steps, node_steps / steps, us(wall), us(mesh_s),
                us(assembly_s), us(solve_s), us(rest), double(picard) / steps,
                double(momentum_it) / steps, double(pressure_it) / steps, us(cpu));
    std::printf("  solves: momentum %.2f, pressure setup %.2f, pressure iterations %.2f; on 2 "
                "threads the setup runs beside the momentum solve and the pressure right-hand "
                "side, which hides %.2f\n",
                us(momentum_s), us(setup_s), us(iterations_s),
                us(std::max(0.0, momentum_s + setup_s + iterations_s - solve_s)));
    std::printf("  tessellation = node selection %.2f + Delaunay %.2f + alpha shape %.2f + "
                "boundary %.2f\n",
                us(stages.select), us(stages.tessellation), us(stages.alpha_shape),
                us(stages.boundary));
    // A fingerprint of the final state, to compare variants of the solver.
    real speed = 0, pressure = 0, height = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        speed += cloud.velocity()[i].norm();
        pressure += cloud.pressure()[i];
        height += cloud.position()[i].z();
    }
    std::printf("  final state: %d nodes, mean |v| %.9g m/s, mean p %.9g Pa, mean z %.9g m\n",
                int(cloud.size()), speed / cloud.size(), pressure / cloud.size(),
                height / cloud.size());
    std::fflush(stdout);
}
} // namespace

int main(int argc, char** argv) {
    frana::tune_allocator();
    const int steps = argc > 1 ? std::atoi(argv[1]) : 20;
    const frana::real h = argc > 2 ? std::atof(argv[2]) : 0.01;
    std::vector<int> thread_counts;
    std::stringstream list(argc > 3 ? argv[3] : "1,2");
    for (std::string t; std::getline(list, t, ',');) thread_counts.push_back(std::atoi(t.c_str()));
    const frana::real tolerance = argc > 4 ? std::atof(argv[4]) : 0;
    const int materials = argc > 5 ? std::atoi(argv[5]) : 1;
    std::printf(
        "3D dam break (0.35 x 0.35 x 0.8 m column in a 1.6 m tank), h = %g m, dt = 5e-4 s%s\n", h,
        materials > 1 ? ", lower half of the column a second material" : "");
    if (tolerance > 0) std::printf("pressure tolerance %g\n", tolerance);
    for (int threads : thread_counts) run(threads, steps, h, tolerance, materials);
}

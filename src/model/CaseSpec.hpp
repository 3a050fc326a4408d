#pragma once
// Everything a case file declares, validated, in SI units (angles in degrees). Built by
// io/case_toml from a TOML file (docs/design.md section 5); consumed by the seeding, the mesher
// and, later, the solver. Defaults live here, beside the fields that use them.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "model/GisSpec.hpp"
#include "model/Material.hpp"
#include "model/ProbeSpec.hpp"
#include "model/SlidingSurface.hpp"
#include "model/Wall.hpp"
#include "model/shapes.hpp"

namespace frana::model {

struct CaseInfo {
    std::string name;
    std::string description;
};

struct TimeSpec {
    real end = 1.0; ///< s, > 0
    real dt = 1e-3; ///< s, > 0
    bool adaptive = false;
    real courant = 0.3; ///< (0, 1]
    real dt_max = 1e-2; ///< s, >= dt
    /// A step whose linear solve fails is taken again at half its dt, up to this many times.
    int retries = 3;
};

struct OutputSpec {
    real every = 0.05; ///< s between VTK outputs, > 0
    bool vtk = true;
    real checkpoint_every = 0; ///< s, 0 = only at the end
};

/// [numerics]: discretisation and meshing parameters.
struct NumericsSpec {
    real spacing = 0; ///< node spacing h, m, > 0 (required)
    real alpha = 1.4; ///< alpha-shape parameter: keep tets with R <= alpha h, > 1
    real picard_tol = 1e-2;
    int picard_max = 6;
    real N = 1000;      ///< rheology regularisation N, s
    real N_slip = 1000; ///< slip-law regularisation, s/m
    real penalty = 1e7; ///< 1/eps of the no-flux penalty
    /// The convective term of the Eulerian basal nodes (seed 5.28). Off by default: lagged in
    /// the Picard iteration it is explicit central convection, and the iteration diverged on a
    /// spreading mass (docs/basal-slip.md).
    bool basal_convection = false;
    /// Start each step's Picard iterations from v^n + dt a^n rather than from v^n
    /// (FractionalStepParams::extrapolate).
    bool extrapolate = true;
    std::string scheme = "fractional_step";
    /// c of the incremental scheme's pressure stabilisation tau = (c rho/dt + ...)^-1
    /// (FractionalStepParams::stabilisation); 0 = none. docs/solver.md has the
    /// measurements behind the default.
    real stabilisation = 10.0;
    std::string solver = "auto";
    real remesh_beta = 0;        ///< remesh when mesh distortion beta > this; 0 = every step
    real sliver_fraction = 1e-3; ///< drop tets with volume < this * mean tet volume
    real r_min = 0.4;            ///< remove a node closer than r_min h to another node
    real r_max = 2.0;            ///< add a node in kept tets with an edge longer than r_max h
    /// Remove a free-surface node only when closer than r_min_surface h to another (<= r_min;
    /// r_min when not given).
    real r_min_surface = 0.4;
    /// Re-add per material as many nodes as were removed, in its stretched free-surface tets,
    /// and remove none of a sheet two layers thick (mesh::AddRemoveParams::node_budget;
    /// docs/solver.md, "The node budget").
    bool node_budget = false;
    /// Refine tets on the free surface where a material's mesh volume falls short of its
    /// volume at t = 0 (docs/solver.md, "Volume control"). Off by default until its
    /// effect on the Lobovsky surge is understood.
    bool volume_control = false;
    /// Keep a tet that fails the alpha test while its circumradius is below advected_alpha h
    /// if its centroid lies in the last step's domain moved to now (mesh/advected_domain.hpp);
    /// 0 = off.
    real advected_alpha = 0;
    /// Keep a tet that fails the alpha test while its circumradius is below memory_alpha h if
    /// the last step's mesh had all its six edges (mesh::AlphaShapeParams::memory_alpha;
    /// docs/mesh.md); 0 = off.
    real memory_alpha = 0;
    /// Drop a new all-free-surface tet whose nodes fly apart, a splash bridging air
    /// (mesh::AlphaShapeParams::drop_splash; docs/mesh.md).
    bool drop_splash = false;
    /// Restore each material's missing kept volume (against t = 0, its flying nodes counted)
    /// over this many steps, by a uniform volume rate in its continuity equation
    /// (solve::StepInputs::dilatation, solve/volume_source.hpp; docs/solver.md, "Volume
    /// relaxation"); 0 = off.
    real volume_relaxation = 0;
    /// The pressure a node brings to the free surface goes to zero over this many steps: each
    /// step takes 1/surface_release of what is left (FractionalStep; docs/solver.md,
    /// "The pressure solve's stopping test"); 1 = at once.
    real surface_release = 2;
    /// The free surface's condition in the pressure equation: "strong" (p = 0 rows) or "weak"
    /// (the Robin faces of solve/weak_surface.hpp; docs/solver.md, "The weak free surface").
    std::string free_surface = "weak";
    real tessellation_margin = 3; ///< fixed nodes farther than this many h from the moving
                                  ///< nodes' box are not tessellated (seed 7.1)
};

/// One named entry of [resolution]: the [numerics] spacing and [time] values it sets in place
/// of theirs; a value left out keeps the one of [numerics] / [time].
struct Resolution {
    std::string name;
    std::optional<real> spacing; ///< m, > 0
    std::optional<real> dt;      ///< s, > 0
    std::optional<real> dt_max;  ///< s, >= the resulting dt
    std::optional<real> end;     ///< s, > 0
};

enum class Lattice { cubic, jittered };

/// A region filled with particles of one material.
struct Block {
    index_t material = invalid_index;
    Shape shape;
    Vec3 velocity = Vec3::Zero();
    /// Jittered by default: a cubic lattice puts eight nodes on one sphere in every cell, its
    /// Delaunay tessellation is degenerate there, and the zero-volume tets it may pick make
    /// the P1 fields non-conforming (the first steps of a flow then blow up locally).
    Lattice lattice = Lattice::jittered;
    real jitter = 0.1;      ///< jittered lattice: max displacement per axis, in units of h
    std::uint64_t seed = 1; ///< jittered lattice: random seed (runs are reproducible)
};

struct CaseSpec {
    std::filesystem::path file; ///< the case file, for messages and relative paths
    CaseInfo info;
    TimeSpec time;
    OutputSpec output;
    NumericsSpec numerics;
    Vec3 gravity{0, 0, -9.81};
    MaterialTable materials;
    std::vector<Block> blocks;
    std::vector<Wall> walls;
    std::vector<ProbeSpec> probes; ///< in the order of the file (and of probes.csv)
    /// [gis]: the terrain and bodies come from rasters instead of [[block]]s and [[wall]]s.
    std::optional<GisSpec> gis;
    std::vector<SlidingSurface> basal; ///< [[basal]] sliding surfaces, in the order of the file
    /// The plan area of the computation, where there is one: a moving particle that leaves it
    /// has no ground under it and leaves the run, its volume counted as outflow (summary.json).
    /// `frana run` sets it for a [gis] case to the prepared sliding surface (the node grid,
    /// where it has data); other cases have none, their walls and surfaces bound the flow.
    std::shared_ptr<const HeightField> domain;
    /// [resolution]: every named resolution, in the order of the file (empty: none declared).
    std::vector<Resolution> resolutions;
    /// The name of the resolution applied to `numerics` and `time` (empty when the case
    /// declares none). It is part of the case's identity: summary.json and the checkpoint's
    /// case hash carry it.
    std::string resolution;
};

} // namespace frana::model

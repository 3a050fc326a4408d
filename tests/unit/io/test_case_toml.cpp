#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/case_builder.hpp"
#include "common/error_message.hpp"
#include "common/test_folder.hpp"
#include "core/error.hpp"
#include "io/case_toml.hpp"

namespace fi = frana::io;
namespace fm = frana::model;
namespace ft = frana::test;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

namespace {

const std::filesystem::path case_file = "cases/test/case.toml";

/// The sections of a small valid case; a test replaces the one it is about.
using Parts = ft::CaseText;

fm::CaseSpec parse(const Parts& p) {
    return fi::parse_case(p.text(), case_file);
}

/// The InputError message of parsing `text`, or ft::no_input_error.
std::string error_of(const std::string& text) {
    return ft::input_error_of([&] { return fi::parse_case(text, case_file); });
}
std::string error_of(const Parts& p) {
    return error_of(p.text());
}

/// The message starts with "FILE: KEY: " and is one line.
void expect_error_at(const std::string& message, const std::string& key) {
    ft::expect_one_line_at(message, case_file.string() + ": " + key);
}

const char* const full_case = R"toml(
gravity = [0.5, -0.25, -9.81]

[case]
name = "dambreak"
description = "Martin and Moyce column"

[time]
end = 2.5
dt = 2e-4
adaptive = true
courant = 0.45
dt_max = 5e-3

[output]
every = 0.02
vtk = false
checkpoint_every = 0.5

[numerics]
spacing = 0.0125
alpha = 1.3
picard_tol = 5e-3
picard_max = 9
N = 2000
N_slip = 500.5
penalty = 1e8
scheme = "monolithic"
stabilisation = 2.5
solver = "cholmod"
remesh_beta = 0.25
sliver_fraction = 2e-3
r_min = 0.35
r_max = 1.75
tessellation_margin = 4

[[material]]
name = "water"
model = "newtonian"
density = 1000
viscosity = 1e-3

[[material]]
name = "sand"
model = "frictional"
density = 1430.5
viscosity = 1.0
friction_angle = 34
yield_alpha = 0.8

[[material]]
name = "mud"
model = "bingham"
density = 1800
viscosity = 10
yield_stress = 100.25

[[block]]
material = "water"
box = [[0, 0, 0], [0.146, 0.1, 0.292]]
velocity = [0.1, 0.2, -0.3]
lattice = "jittered"
jitter = 0.2
seed = 42

[[block]]
material = "sand"
cylinder = {base = [1, 2, 3], axis = [0, 0, 2], radius = 0.05, height = 0.1}

[[block]]
material = "mud"
sphere = {centre = [0.5, 0.25, 0.75], radius = 0.04}

[[wall]]
box = [[0, 0, 0], [0.584, 0.1, 0.5]]
open_top = false
slip = true

[[wall]]
plane = {point = [0, 0, -0.5], normal = [0, 0, 3]}
extent = [[-1, -2], [1.5, 2.5]]
velocity = [0.1, 0, 0]

[[probe]]
name = "front"
kind = "front"
material = "water"
axis = "-y"

[[probe]]
name = "g1"
kind = "gauge"
material = "water"
point = [0.3, 0.05]
radius = 0.02

[[probe]]
name = "F"
kind = "force"
wall = 2

[[probe]]
name = "V"
kind = "volume"
material = "mud"

[[probe]]
name = "E"
kind = "kinetic"
material = "sand"

[[probe]]
name = "c"
kind = "centroid"
material = "sand"
)toml";

} // namespace

TEST(CaseToml, FullCaseRoundTripsEveryField) {
    const fm::CaseSpec s = fi::parse_case(full_case, case_file);
    EXPECT_EQ(s.file, case_file);
    EXPECT_EQ(s.info.name, "dambreak");
    EXPECT_EQ(s.info.description, "Martin and Moyce column");
    EXPECT_EQ(s.gravity, frana::Vec3(0.5, -0.25, -9.81));

    EXPECT_EQ(s.time.end, 2.5);
    EXPECT_EQ(s.time.dt, 2e-4);
    EXPECT_TRUE(s.time.adaptive);
    EXPECT_EQ(s.time.courant, 0.45);
    EXPECT_EQ(s.time.dt_max, 5e-3);

    EXPECT_EQ(s.output.every, 0.02);
    EXPECT_FALSE(s.output.vtk);
    EXPECT_EQ(s.output.checkpoint_every, 0.5);

    const fm::NumericsSpec& n = s.numerics;
    EXPECT_EQ(n.spacing, 0.0125);
    EXPECT_EQ(n.alpha, 1.3);
    EXPECT_EQ(n.picard_tol, 5e-3);
    EXPECT_EQ(n.stabilisation, 2.5);
    EXPECT_EQ(n.picard_max, 9);
    EXPECT_EQ(n.N, 2000.0);
    EXPECT_EQ(n.N_slip, 500.5);
    EXPECT_EQ(n.penalty, 1e8);
    EXPECT_EQ(n.scheme, "monolithic");
    EXPECT_EQ(n.solver, "cholmod");
    EXPECT_EQ(n.remesh_beta, 0.25);
    EXPECT_EQ(n.sliver_fraction, 2e-3);
    EXPECT_EQ(n.r_min, 0.35);
    EXPECT_EQ(n.r_max, 1.75);
    EXPECT_EQ(n.tessellation_margin, 4.0);

    ASSERT_EQ(s.materials.size(), 3);
    const fm::Material& water = s.materials[0];
    EXPECT_EQ(water.name, "water");
    EXPECT_EQ(water.model, fm::Rheology::newtonian);
    EXPECT_EQ(water.density, 1000.0);
    EXPECT_EQ(water.viscosity, 1e-3);
    const fm::Material& sand = s.materials[1];
    EXPECT_EQ(sand.name, "sand");
    EXPECT_EQ(sand.model, fm::Rheology::frictional);
    EXPECT_EQ(sand.density, 1430.5);
    EXPECT_EQ(sand.viscosity, 1.0);
    EXPECT_EQ(sand.friction_angle, 34.0);
    EXPECT_EQ(sand.yield_alpha, 0.8);
    const fm::Material& mud = s.materials[2];
    EXPECT_EQ(mud.name, "mud");
    EXPECT_EQ(mud.model, fm::Rheology::bingham);
    EXPECT_EQ(mud.density, 1800.0);
    EXPECT_EQ(mud.viscosity, 10.0);
    EXPECT_EQ(mud.yield_stress, 100.25);

    ASSERT_EQ(s.blocks.size(), 3u);
    const fm::Block& b0 = s.blocks[0];
    EXPECT_EQ(b0.material, 0);
    ASSERT_TRUE(std::holds_alternative<fm::Box>(b0.shape));
    EXPECT_EQ(std::get<fm::Box>(b0.shape).lo, frana::Vec3(0, 0, 0));
    EXPECT_EQ(std::get<fm::Box>(b0.shape).hi, frana::Vec3(0.146, 0.1, 0.292));
    EXPECT_EQ(b0.velocity, frana::Vec3(0.1, 0.2, -0.3));
    EXPECT_EQ(b0.lattice, fm::Lattice::jittered);
    EXPECT_EQ(b0.jitter, 0.2);
    EXPECT_EQ(b0.seed, 42u);

    const fm::Block& b1 = s.blocks[1];
    EXPECT_EQ(b1.material, 1);
    ASSERT_TRUE(std::holds_alternative<fm::Cylinder>(b1.shape));
    const auto& cyl = std::get<fm::Cylinder>(b1.shape);
    EXPECT_EQ(cyl.base, frana::Vec3(1, 2, 3));
    EXPECT_EQ(cyl.axis, frana::Vec3(0, 0, 1));
    EXPECT_EQ(cyl.radius, 0.05);
    EXPECT_EQ(cyl.height, 0.1);

    const fm::Block& b2 = s.blocks[2];
    EXPECT_EQ(b2.material, 2);
    ASSERT_TRUE(std::holds_alternative<fm::Sphere>(b2.shape));
    EXPECT_EQ(std::get<fm::Sphere>(b2.shape).centre, frana::Vec3(0.5, 0.25, 0.75));
    EXPECT_EQ(std::get<fm::Sphere>(b2.shape).radius, 0.04);

    ASSERT_EQ(s.walls.size(), 2u);
    ASSERT_TRUE(std::holds_alternative<fm::BoxWall>(s.walls[0].geometry));
    const auto& box = std::get<fm::BoxWall>(s.walls[0].geometry);
    EXPECT_EQ(box.box.lo, frana::Vec3(0, 0, 0));
    EXPECT_EQ(box.box.hi, frana::Vec3(0.584, 0.1, 0.5));
    EXPECT_FALSE(box.open_top);
    EXPECT_TRUE(s.walls[0].slip);
    EXPECT_EQ(s.walls[0].velocity, frana::Vec3::Zero());
    ASSERT_TRUE(std::holds_alternative<fm::PlaneWall>(s.walls[1].geometry));
    const auto& plane = std::get<fm::PlaneWall>(s.walls[1].geometry);
    EXPECT_EQ(plane.point, frana::Vec3(0, 0, -0.5));
    EXPECT_EQ(plane.normal, frana::Vec3(0, 0, 1));
    EXPECT_EQ(plane.lo[0], -1.0);
    EXPECT_EQ(plane.lo[1], -2.0);
    EXPECT_EQ(plane.hi[0], 1.5);
    EXPECT_EQ(plane.hi[1], 2.5);
    EXPECT_FALSE(s.walls[1].slip);
    EXPECT_EQ(s.walls[1].velocity, frana::Vec3(0.1, 0, 0));

    ASSERT_EQ(s.probes.size(), 6u);
    const fm::ProbeSpec& front = s.probes[0];
    EXPECT_EQ(front.name, "front");
    EXPECT_EQ(front.kind, fm::ProbeKind::front);
    EXPECT_EQ(front.material, 0);
    EXPECT_EQ(front.axis, 1);
    EXPECT_TRUE(front.minimum);
    const fm::ProbeSpec& gauge = s.probes[1];
    EXPECT_EQ(gauge.name, "g1");
    EXPECT_EQ(gauge.kind, fm::ProbeKind::gauge);
    EXPECT_EQ(gauge.material, 0);
    EXPECT_EQ(gauge.point[0], 0.3);
    EXPECT_EQ(gauge.point[1], 0.05);
    EXPECT_EQ(gauge.radius, 0.02);
    const fm::ProbeSpec& force = s.probes[2];
    EXPECT_EQ(force.name, "F");
    EXPECT_EQ(force.kind, fm::ProbeKind::force);
    EXPECT_EQ(force.wall, 1); // 0-based inside the code
    EXPECT_EQ(force.material, frana::invalid_index);
    EXPECT_EQ(s.probes[3].kind, fm::ProbeKind::volume);
    EXPECT_EQ(s.probes[3].material, 2);
    EXPECT_EQ(s.probes[4].kind, fm::ProbeKind::kinetic);
    EXPECT_EQ(s.probes[4].material, 1);
    EXPECT_EQ(s.probes[5].kind, fm::ProbeKind::centroid);
    EXPECT_EQ(s.probes[5].material, 1);
}

TEST(CaseToml, OmittedKeysKeepTheDefaults) {
    Parts p;
    p.walls = "[[wall]]\nbox = [[0, 0, 0], [1, 1, 1]]\n";
    const fm::CaseSpec s = parse(p);
    const fm::CaseSpec defaults;
    EXPECT_EQ(s.info.description, "");
    EXPECT_EQ(s.time.end, defaults.time.end);
    EXPECT_EQ(s.time.dt, defaults.time.dt);
    EXPECT_EQ(s.time.adaptive, defaults.time.adaptive);
    EXPECT_EQ(s.time.courant, defaults.time.courant);
    EXPECT_EQ(s.time.dt_max, defaults.time.dt_max);
    EXPECT_EQ(s.output.every, defaults.output.every);
    EXPECT_EQ(s.output.vtk, defaults.output.vtk);
    EXPECT_EQ(s.output.checkpoint_every, defaults.output.checkpoint_every);
    EXPECT_EQ(s.numerics.spacing, 0.01);
    EXPECT_EQ(s.numerics.alpha, defaults.numerics.alpha);
    EXPECT_EQ(s.numerics.picard_max, defaults.numerics.picard_max);
    EXPECT_EQ(s.numerics.scheme, "fractional_step");
    EXPECT_EQ(s.numerics.stabilisation, defaults.numerics.stabilisation);
    EXPECT_EQ(s.numerics.solver, defaults.numerics.solver);
    EXPECT_EQ(s.numerics.r_min, defaults.numerics.r_min);
    EXPECT_EQ(s.numerics.tessellation_margin, defaults.numerics.tessellation_margin);
    EXPECT_EQ(s.gravity, frana::Vec3(0, 0, -9.81));
    ASSERT_EQ(s.blocks.size(), 1u);
    EXPECT_EQ(s.blocks[0].velocity, frana::Vec3::Zero());
    EXPECT_EQ(s.blocks[0].lattice, fm::Lattice::jittered);
    EXPECT_EQ(s.blocks[0].jitter, 0.1);
    EXPECT_EQ(s.blocks[0].seed, 1u);
    ASSERT_EQ(s.walls.size(), 1u);
    EXPECT_TRUE(std::get<fm::BoxWall>(s.walls[0].geometry).open_top);
    EXPECT_FALSE(s.walls[0].slip);
}

TEST(CaseToml, FrictionalYieldAlphaDefaultsToMohrCoulombInSimpleShear) {
    Parts p;
    p.materials += "[[material]]\nname = \"sand\"\nmodel = \"frictional\"\ndensity = 1400\n"
                   "viscosity = 1\nfriction_angle = 30\n";
    const fm::CaseSpec s = parse(p);
    ASSERT_EQ(s.materials.size(), 2);
    EXPECT_EQ(s.materials[1].yield_alpha, std::numbers::sqrt3);
    EXPECT_EQ(s.materials[1].friction_angle, 30.0);
}

TEST(CaseToml, CylinderAxisAndPlaneNormalAreNormalised) {
    Parts p;
    p.blocks += "[[block]]\nmaterial = \"water\"\n"
                "cylinder = {base = [0, 0, 0], axis = [3, 0, 4], radius = 0.1, height = 0.2}\n";
    p.walls = "[[wall]]\nplane = {point = [0, 0, 0], normal = [0, -2, 0]}\n"
              "extent = [[0, 0], [1, 1]]\n";
    const fm::CaseSpec s = parse(p);
    const frana::Vec3 axis = std::get<fm::Cylinder>(s.blocks[1].shape).axis;
    EXPECT_DOUBLE_EQ(axis.x(), 0.6);
    EXPECT_DOUBLE_EQ(axis.y(), 0.0);
    EXPECT_DOUBLE_EQ(axis.z(), 0.8);
    EXPECT_EQ(std::get<fm::PlaneWall>(s.walls[0].geometry).normal, frana::Vec3(0, -1, 0));
}

TEST(CaseToml, SphereAcceptsAmericanCenter) {
    Parts p;
    p.blocks = "[[block]]\nmaterial = \"water\"\nsphere = {center = [1, 2, 3], radius = 0.5}\n";
    const fm::CaseSpec s = parse(p);
    EXPECT_EQ(std::get<fm::Sphere>(s.blocks[0].shape).centre, frana::Vec3(1, 2, 3));
    EXPECT_EQ(std::get<fm::Sphere>(s.blocks[0].shape).radius, 0.5);

    p.blocks = "[[block]]\nmaterial = \"water\"\n"
               "sphere = {center = [1, 2, 3], centre = [1, 2, 3], radius = 0.5}\n";
    expect_error_at(error_of(p), "block[1].sphere.center");
}

TEST(CaseToml, LoadCaseReadsTheFileAndKeepsItsPath) {
    const std::filesystem::path dir = std::filesystem::path(FRANA_TEST_OUTPUT_DIR) / "case_toml";
    std::filesystem::create_directories(dir);
    const std::filesystem::path file = dir / "load.toml";
    std::ofstream(file) << Parts{}.text();
    const fm::CaseSpec s = fi::load_case(file);
    EXPECT_EQ(s.file, file);
    EXPECT_EQ(s.info.name, "test");
    EXPECT_EQ(s.numerics.spacing, 0.01);
}

TEST(CaseToml, MissingFileCannotBeRead) {
    const std::filesystem::path file = "/nonexistent/frana/no_such.toml";
    EXPECT_EQ(ft::input_error_of([&] { return fi::load_case(file); }),
              file.string() + ": cannot read the case file");
}

TEST(CaseToml, SyntaxErrorGivesFileLineAndColumn) {
    const std::string message = error_of("[case]\nname = \"x\"\n[numerics]\nspacing = = 0.01\n");
    EXPECT_THAT(message, StartsWith(case_file.string() + ":4:"));
    EXPECT_THAT(message, HasSubstr("invalid TOML"));
    EXPECT_THAT(message, Not(HasSubstr("\n")));
}

TEST(CaseToml, UnknownKeyNamesFileAndKey) {
    Parts p;
    p.numerics = "spacing = 0.01\nspcing = 0.02\n";
    const std::string message = error_of(p);
    expect_error_at(message, "numerics.spcing");
    EXPECT_THAT(message, HasSubstr("unknown key"));
    EXPECT_THAT(message, HasSubstr("spacing, alpha, picard_tol"));
}

TEST(CaseToml, UnknownKeyInEveryTableIsAnError) {
    Parts p;
    p.top = "gravty = [0, 0, -9.81]\n";
    expect_error_at(error_of(p), "gravty");
    p = Parts{};
    p.info += "autor = \"me\"\n";
    expect_error_at(error_of(p), "case.autor");
    p = Parts{};
    p.time = "step = 0.1\n";
    expect_error_at(error_of(p), "time.step");
    p = Parts{};
    p.output = "csv = true\n";
    expect_error_at(error_of(p), "output.csv");
    p = Parts{};
    p.materials += "[[material]]\nname = \"b\"\nmodel = \"newtonian\"\ndensity = 1\n"
                   "viscosity = 1\ncolour = \"red\"\n";
    expect_error_at(error_of(p), "material[2].colour");
    p = Parts{};
    p.blocks += "[[block]]\nmaterial = \"water\"\n"
                "sphere = {centre = [0, 0, 0], radius = 1, radios = 2}\n";
    expect_error_at(error_of(p), "block[2].sphere.radios");
    p = Parts{};
    p.walls = "[[wall]]\nplane = {point = [0, 0, 0], normal = [0, 0, 1], up = 1}\n"
              "extent = [[0, 0], [1, 1]]\n";
    expect_error_at(error_of(p), "wall[1].plane.up");
}

TEST(CaseToml, RetriesOfAFailedStepAreASmallCount) {
    Parts p;
    EXPECT_EQ(parse(p).time.retries, 3);
    p.time = "retries = 0\n";
    EXPECT_EQ(parse(p).time.retries, 0);
    p.time = "retries = 21\n";
    EXPECT_EQ(error_of(p),
              case_file.string() + ": time.retries: 21 is too large (expected an integer <= 20)");
    p.time = "retries = 1.5\n";
    EXPECT_NE(error_of(p).find("time.retries: is a float"), std::string::npos) << error_of(p);
}

TEST(CaseToml, NegativeSpacingIsOutOfRange) {
    Parts p;
    p.numerics = "spacing = -0.01\n";
    const std::string message = error_of(p);
    expect_error_at(message, "numerics.spacing");
    EXPECT_THAT(message, HasSubstr("-0.01 is out of range (expected a number > 0)"));
}

TEST(CaseToml, WrongTypeNamesKeyAndExpectedType) {
    Parts p;
    p.numerics = "spacing = \"0.01\"\n";
    EXPECT_EQ(error_of(p),
              case_file.string() + ": numerics.spacing: is a string (expected a number > 0)");
    p = Parts{};
    p.output = "vtk = 1\n";
    EXPECT_EQ(error_of(p),
              case_file.string() + ": output.vtk: is an integer (expected true or false)");
    p = Parts{};
    p.numerics += "picard_max = 6.5\n";
    EXPECT_EQ(error_of(p),
              case_file.string() + ": numerics.picard_max: is a float (expected an integer >= 1)");
    p = Parts{};
    p.materials.clear();
    p.top = "material = 3\n";
    EXPECT_EQ(error_of(p),
              case_file.string() +
                  ": material: is an integer (expected an array of tables [[material]])");
}

TEST(CaseToml, NanAndInfinityAreRejected) {
    Parts p;
    p.numerics = "spacing = nan\n";
    std::string message = error_of(p);
    expect_error_at(message, "numerics.spacing");
    EXPECT_THAT(message, HasSubstr("not finite"));
    p = Parts{};
    p.top = "gravity = [0, 0, -inf]\n";
    message = error_of(p);
    expect_error_at(message, "gravity[3]");
    EXPECT_THAT(message, HasSubstr("not finite"));
}

TEST(CaseToml, VectorsNeedExactlyThreeNumbers) {
    Parts p;
    p.top = "gravity = [0, -9.81]\n";
    std::string message = error_of(p);
    expect_error_at(message, "gravity");
    EXPECT_THAT(message, HasSubstr("has 2 elements (expected an array of 3 numbers)"));
    p = Parts{};
    p.blocks += "[[block]]\nmaterial = \"water\"\nbox = [[0, 0, 0], [1, 1, 1]]\n"
                "velocity = [0, \"1\", 0]\n";
    expect_error_at(error_of(p), "block[2].velocity[2]");
}

TEST(CaseToml, MissingRequiredKeyIsNamed) {
    Parts p;
    p.numerics = "alpha = 1.5\n";
    std::string message = error_of(p);
    expect_error_at(message, "numerics.spacing");
    EXPECT_THAT(message, HasSubstr("missing required key"));
    p = Parts{};
    p.info = "description = \"no name\"\n";
    expect_error_at(error_of(p), "case.name");
    p = Parts{};
    p.materials = "[[material]]\nname = \"water\"\nmodel = \"newtonian\"\nviscosity = 1e-3\n";
    expect_error_at(error_of(p), "material[1].density");
    p = Parts{};
    p.materials += "[[material]]\nname = \"mud\"\nmodel = \"bingham\"\ndensity = 1800\n"
                   "viscosity = 10\n";
    expect_error_at(error_of(p), "material[2].yield_stress");
    EXPECT_THAT(error_of("[numerics]\nspacing = 0.01\n"),
                StartsWith(case_file.string() + ": case: "));
}

TEST(CaseToml, EmptyCaseNameIsRejected) {
    Parts p;
    p.info = "name = \"\"\n";
    EXPECT_EQ(error_of(p),
              case_file.string() + ": case.name: is empty (expected a non-empty string)");
}

TEST(CaseToml, UnknownMaterialNameListsDeclaredMaterials) {
    Parts p;
    p.materials += "[[material]]\nname = \"sand\"\nmodel = \"frictional\"\ndensity = 1400\n"
                   "viscosity = 1\nfriction_angle = 30\n";
    p.blocks += "[[block]]\nmaterial = \"mud\"\nbox = [[0, 0, 0], [1, 1, 1]]\n";
    const std::string message = error_of(p);
    expect_error_at(message, "block[2].material");
    EXPECT_THAT(message, HasSubstr("unknown material \"mud\""));
    EXPECT_THAT(message, HasSubstr("water, sand"));
}

TEST(CaseToml, DuplicateMaterialNameIsRejected) {
    Parts p;
    p.materials += "[[material]]\nname = \"water\"\nmodel = \"newtonian\"\ndensity = 1000\n"
                   "viscosity = 1e-3\n";
    const std::string message = error_of(p);
    expect_error_at(message, "material[2].name");
    EXPECT_THAT(message, HasSubstr("declared twice"));
}

TEST(CaseToml, FrictionAngleOutsideZeroToNinetyIsRejected) {
    for (const char* angle : {"90", "0", "-5", "120.5"}) {
        SCOPED_TRACE(angle);
        Parts p;
        p.materials += std::string("[[material]]\nname = \"sand\"\nmodel = \"frictional\"\n"
                                   "density = 1400\nviscosity = 1\nfriction_angle = ") +
                       angle + "\n";
        const std::string message = error_of(p);
        expect_error_at(message, "material[2].friction_angle");
        EXPECT_THAT(message, HasSubstr("(expected a number in (0, 90))"));
    }
}

TEST(CaseToml, KeyOfAnotherRheologyIsRejected) {
    Parts p;
    p.materials = "[[material]]\nname = \"water\"\nmodel = \"newtonian\"\ndensity = 1000\n"
                  "viscosity = 1e-3\nyield_stress = 5\n";
    std::string message = error_of(p);
    expect_error_at(message, "material[1].yield_stress");
    EXPECT_THAT(message, HasSubstr("does not apply to a newtonian material"));
    p.materials = "[[material]]\nname = \"water\"\nmodel = \"bingham\"\ndensity = 1000\n"
                  "viscosity = 1e-3\nyield_stress = 5\nfriction_angle = 30\n";
    expect_error_at(error_of(p), "material[1].friction_angle");
    p.materials = "[[material]]\nname = \"water\"\nmodel = \"newtonian\"\ndensity = 1000\n"
                  "viscosity = 1e-3\nyield_alpha = 1\n";
    expect_error_at(error_of(p), "material[1].yield_alpha");
}

TEST(CaseToml, UnknownChoiceListsTheValidOnes) {
    Parts p;
    p.materials = "[[material]]\nname = \"water\"\nmodel = \"plastic\"\ndensity = 1000\n"
                  "viscosity = 1e-3\n";
    std::string message = error_of(p);
    expect_error_at(message, "material[1].model");
    EXPECT_THAT(message, HasSubstr("(expected one of newtonian, bingham, frictional)"));
    p = Parts{};
    p.numerics += "scheme = \"explicit\"\n";
    message = error_of(p);
    expect_error_at(message, "numerics.scheme");
    EXPECT_THAT(message, HasSubstr("fractional_step, fractional_step_seed, monolithic"));
    p = Parts{};
    p.blocks += "lattice = \"hexagonal\"\n";
    expect_error_at(error_of(p), "block[1].lattice");
}

TEST(CaseToml, EveryRangeBoundIsChecked) {
    struct Bad {
        std::string Parts::*section;
        const char* line;
        const char* key;
    };
    const Bad cases[] = {
        {&Parts::time, "end = 0\n", "time.end"},
        {&Parts::time, "dt = -1e-3\n", "time.dt"},
        {&Parts::time, "courant = 0\n", "time.courant"},
        {&Parts::time, "courant = 1.01\n", "time.courant"},
        {&Parts::time, "dt = 1e-3\ndt_max = 5e-4\n", "time.dt_max"},
        {&Parts::time, "dt = 0.05\n", "time.dt_max"},
        {&Parts::output, "every = 0\n", "output.every"},
        {&Parts::output, "checkpoint_every = -1\n", "output.checkpoint_every"},
        {&Parts::numerics, "alpha = 1\n", "numerics.alpha"},
        {&Parts::numerics, "picard_tol = 1\n", "numerics.picard_tol"},
        {&Parts::numerics, "picard_tol = 0\n", "numerics.picard_tol"},
        {&Parts::numerics, "stabilisation = -1\n", "numerics.stabilisation"},
        {&Parts::numerics, "picard_max = 0\n", "numerics.picard_max"},
        {&Parts::numerics, "picard_max = 3000000000\n", "numerics.picard_max"},
        {&Parts::numerics, "N = 0\n", "numerics.N"},
        {&Parts::numerics, "N_slip = -1\n", "numerics.N_slip"},
        {&Parts::numerics, "penalty = 0\n", "numerics.penalty"},
        {&Parts::numerics, "solver = \"\"\n", "numerics.solver"},
        {&Parts::numerics, "remesh_beta = -0.1\n", "numerics.remesh_beta"},
        {&Parts::numerics, "sliver_fraction = 0.5\n", "numerics.sliver_fraction"},
        {&Parts::numerics, "r_min = 1\n", "numerics.r_min"},
        {&Parts::numerics, "r_min = 0\n", "numerics.r_min"},
        {&Parts::numerics, "r_max = 1\n", "numerics.r_max"},
        {&Parts::numerics, "tessellation_margin = 0.5\n", "numerics.tessellation_margin"},
        {&Parts::numerics, "advected_alpha = -1\n", "numerics.advected_alpha"},
        {&Parts::numerics, "alpha = 1.4\nadvected_alpha = 1.2\n", "numerics.advected_alpha"},
        {&Parts::numerics, "memory_alpha = -1\n", "numerics.memory_alpha"},
        {&Parts::numerics, "alpha = 1.4\nmemory_alpha = 1.2\n", "numerics.memory_alpha"},
        {&Parts::numerics, "drop_splash = 1\n", "numerics.drop_splash"},
        {&Parts::numerics, "volume_relaxation = -1\n", "numerics.volume_relaxation"},
        {&Parts::numerics, "volume_relaxation = 0.5\n", "numerics.volume_relaxation"},
        {&Parts::numerics, "surface_release = 0.5\n", "numerics.surface_release"},
        {&Parts::materials,
         "[[material]]\nname = \"b\"\nmodel = \"newtonian\"\ndensity = 0\nviscosity = 1\n",
         "material[2].density"},
        {&Parts::materials,
         "[[material]]\nname = \"b\"\nmodel = \"newtonian\"\ndensity = 1\nviscosity = 0\n",
         "material[2].viscosity"},
        {&Parts::materials,
         "[[material]]\nname = \"b\"\nmodel = \"bingham\"\ndensity = 1\nviscosity = 1\n"
         "yield_stress = -1\n",
         "material[2].yield_stress"},
        {&Parts::materials,
         "[[material]]\nname = \"b\"\nmodel = \"frictional\"\ndensity = 1\nviscosity = 1\n"
         "friction_angle = 30\nyield_alpha = 0\n",
         "material[2].yield_alpha"},
        {&Parts::blocks, "jitter = 0.46\n", "block[1].jitter"},
        {&Parts::blocks, "seed = -1\n", "block[1].seed"},
    };
    for (const Bad& bad : cases) {
        SCOPED_TRACE(bad.line);
        Parts p;
        p.*bad.section += bad.line;
        expect_error_at(error_of(p), bad.key);
    }
}

TEST(CaseToml, BlockNeedsExactlyOneValidShape) {
    Parts p;
    p.blocks = "[[block]]\nmaterial = \"water\"\n";
    std::string message = error_of(p);
    expect_error_at(message, "block[1]");
    EXPECT_THAT(message,
                HasSubstr("no shape (expected exactly one of box, cylinder, sphere, layer)"));
    p.blocks = "[[block]]\nmaterial = \"water\"\nbox = [[0, 0, 0], [1, 1, 1]]\n"
               "sphere = {centre = [0, 0, 0], radius = 1}\n";
    EXPECT_THAT(error_of(p), HasSubstr("block[1]: more than one shape: box and sphere"));
    p.blocks = "[[block]]\nmaterial = \"water\"\nbox = [[0, 0, 0], [1, -1, 1]]\n";
    expect_error_at(error_of(p), "block[1].box");
    p.blocks = "[[block]]\nmaterial = \"water\"\n"
               "cylinder = {base = [0, 0, 0], axis = [0, 0, 0], radius = 1, height = 1}\n";
    message = error_of(p);
    expect_error_at(message, "block[1].cylinder.axis");
    EXPECT_THAT(message, HasSubstr("nonzero"));
    p.blocks = "[[block]]\nmaterial = \"water\"\n"
               "cylinder = {base = [0, 0, 0], axis = [0, 0, 1], height = 1}\n";
    expect_error_at(error_of(p), "block[1].cylinder.radius");
    p.blocks = "[[block]]\nmaterial = \"water\"\nsphere = {centre = [0, 0, 0], radius = 0}\n";
    expect_error_at(error_of(p), "block[1].sphere.radius");
}

TEST(CaseToml, BlockThinnerThanTwoSpacingsIsRejected) {
    Parts p;
    p.blocks += "[[block]]\nmaterial = \"water\"\nbox = [[0, 0, 0], [1, 0.015, 1]]\n";
    const std::string message = error_of(p);
    expect_error_at(message, "block[2]");
    EXPECT_THAT(message, HasSubstr("smaller than spacing"));
    // Exactly two spacings with decimal round-off in the corners passes.
    p.blocks = "[[block]]\nmaterial = \"water\"\nbox = [[0.1, 0.1, 0.1], [0.12, 0.12, 0.12]]\n";
    EXPECT_EQ(parse(p).blocks.size(), 1u);
    p.blocks = "[[block]]\nmaterial = \"water\"\nsphere = {centre = [0, 0, 0], radius = 0.009}\n";
    expect_error_at(error_of(p), "block[1]");
}

TEST(CaseToml, NoMaterialOrNoBlockIsAnError) {
    Parts p;
    p.materials.clear();
    p.blocks.clear();
    expect_error_at(error_of(p), "material");
    p = Parts{};
    p.blocks.clear();
    const std::string message = error_of(p);
    expect_error_at(message, "block");
    EXPECT_THAT(message, HasSubstr("at least one [[block]]"));
}

TEST(CaseToml, WallGeometryIsCheckedPerKind) {
    Parts p;
    p.walls = "[[wall]]\nmesh = \"obstacle.stl\"\n";
    std::string message = error_of(p);
    expect_error_at(message, "wall[1].mesh");
    // The mesh is looked for beside the case file.
    EXPECT_THAT(message, HasSubstr("cases/test/obstacle.stl: cannot read (no such file)"));
    p.walls = "[[wall]]\nplane = {point = [0, 0, 0], normal = [0, 0, 1]}\n";
    message = error_of(p);
    expect_error_at(message, "wall[1].extent");
    EXPECT_THAT(message, HasSubstr("missing required key"));
    p.walls = "[[wall]]\nplane = {point = [0, 0, 0], normal = [0, 0, 1]}\n"
              "extent = [[0, 0], [1, 1]]\nopen_top = true\n";
    expect_error_at(error_of(p), "wall[1].open_top");
    p.walls = "[[wall]]\nbox = [[0, 0, 0], [1, 1, 1]]\nextent = [[0, 0], [1, 1]]\n";
    expect_error_at(error_of(p), "wall[1].extent");
    p.walls = "[[wall]]\nplane = {point = [0, 0, 0], normal = [0, 0, 1]}\n"
              "extent = [[0, 1], [1, 1]]\n";
    expect_error_at(error_of(p), "wall[1].extent");
    p.walls = "[[wall]]\nplane = {point = [0, 0, 0], normal = [0, 0, 0]}\n"
              "extent = [[0, 0], [1, 1]]\n";
    expect_error_at(error_of(p), "wall[1].plane.normal");
    p.walls = "[[wall]]\nslip = true\n";
    expect_error_at(error_of(p), "wall[1]");
}

TEST(CaseToml, GisExcludesBlocks) {
    Parts p;
    p.tail = "[gis]\ndem = \"dem.tif\"\nspacing = 0.01\n";
    EXPECT_EQ(error_of(p), case_file.string() +
                               ": block: [[block]] cannot be combined with [gis] (expected "
                               "[[gis.release]] or [[gis.reservoir]])");
}

namespace {
/// Parts with a second material (sand) and `basal` as the [[basal]] entries.
Parts with_basal(const std::string& basal) {
    Parts p;
    p.materials += "[[material]]\nname = \"sand\"\nmodel = \"frictional\"\ndensity = 1400\n"
                   "viscosity = 1\nfriction_angle = 30\n";
    p.tail = basal;
    return p;
}

const std::string both_laws = "slip = [{material = \"sand\", h_slip = 0.04, friction_angle = "
                              "28}, {material = \"water\", h_slip = 0, friction_angle = 0}]\n";
const std::string floor_plane = "plane = {point = [0, 0, 0], normal = [0, 0, 2]}\n"
                                "extent = [[0, 0], [2, 0.1]]\n";
} // namespace

TEST(CaseToml, BasalPlaneIsReadWithItsLaws) {
    const fm::CaseSpec spec = parse(with_basal("[[basal]]\n" + floor_plane + both_laws));
    ASSERT_EQ(spec.basal.size(), 1U);
    const fm::SlidingSurface& b = spec.basal[0];
    EXPECT_EQ(b.name, "basal[1]");
    const auto* plane = std::get_if<fm::PlaneWall>(&b.geometry);
    ASSERT_NE(plane, nullptr);
    EXPECT_EQ(plane->normal, frana::Vec3::UnitZ());
    EXPECT_EQ(plane->hi[0], 2);
    ASSERT_EQ(b.slip.size(), 2U);
    const fm::SlipLaw* sand = b.law(spec.materials.find("sand"));
    ASSERT_NE(sand, nullptr);
    EXPECT_EQ(sand->h_slip, 0.04);
    EXPECT_EQ(sand->friction_angle, 28);
    EXPECT_EQ(b.law(spec.materials.find("water"))->h_slip, 0);
}

TEST(CaseToml, BadBasalSurfacesNameTheirKey) {
    const std::string ok = "[[basal]]\n" + floor_plane + both_laws;
    const auto expect = [&](const std::string& basal, const std::string& key,
                            const std::string& text) {
        const std::string message = error_of(with_basal(basal));
        expect_error_at(message, key);
        EXPECT_THAT(message, HasSubstr(text)) << message;
    };
    expect("[[basal]]\n" + both_laws, "basal[1]", "no geometry");
    expect("[[basal]]\n" + floor_plane + "mesh = \"a.obj\"\n" + both_laws, "basal[1]",
           "more than one geometry");
    expect("[[basal]]\ndem = \"dem.tif\"\n" + both_laws, "basal[1].dem", "[gis] section");
    expect("[[basal]]\nsurface = \"gis\"\n" + both_laws, "basal[1].surface", "needs a [gis]");
    expect("[[basal]]\nmesh = \"a.obj\"\nextent = [[0, 0], [1, 1]]\n" + both_laws,
           "basal[1].extent", "extent only with plane");
    expect("[[basal]]\nplane = {point = [0, 0, 0], normal = [0, 0, 1]}\n" + both_laws,
           "basal[1].extent", "missing required key");
    expect("[[basal]]\nplane = {point = [0, 0, 0], normal = [0, 0.1, -1]}\n"
           "extent = [[0, 0], [1, 1]]\n" +
               both_laws,
           "basal[1].plane.normal", "points along gravity");
    expect("[[basal]]\n" + floor_plane + "slp = []\n" + both_laws, "basal[1].slp", "unknown key");
    // The second surface, its first law.
    expect(ok + "[[basal]]\n" + floor_plane +
               "slip = [{material = \"sand\", h_slip = -1, friction_angle = 28}]\n",
           "basal[2].slip[1].h_slip", ">= 0");
    expect("[[basal]]\n" + floor_plane +
               "slip = [{material = \"sand\", h_slip = 0, friction_angle = 90}, "
               "{material = \"water\", h_slip = 0, friction_angle = 0}]\n",
           "basal[1].slip[1].friction_angle", "[0, 90)");
    expect("[[basal]]\n" + floor_plane +
               "slip = [{material = \"mud\", h_slip = 0, friction_angle = 0}]\n",
           "basal[1].slip[1].material", "unknown material \"mud\"");
    expect("[[basal]]\n" + floor_plane +
               "slip = [{material = \"sand\", h_slip = 0, friction_angle = 0}, "
               "{material = \"sand\", h_slip = 1, friction_angle = 0}]\n",
           "basal[1].slip[2].material", "basal[1].slip[1]");
    expect("[[basal]]\n" + floor_plane +
               "slip = [{material = \"sand\", h_slip = 0, friction_angle = 0}]\n",
           "basal[1].slip", "no law for material \"water\"");
    expect("[[basal]]\n" + floor_plane, "basal[1].slip", "h_slip = 0");
    expect("[[basal]]\nmesh = \"chute.obj\"\n" + both_laws, "basal[1].mesh",
           "cases/test/chute.obj: cannot read");
}

namespace {
/// A folder for the mesh files of [[basal]] mesh = "...", and the case beside them.
class CaseTomlBasalMesh : public frana::test::TestFolder {
protected:
    /// Writes an OBJ of these vertices and faces (0-based indices).
    void obj(const std::string& name, const std::vector<frana::Vec3>& v,
             const std::vector<std::vector<int>>& faces) const {
        std::ofstream out(dir_ / name);
        for (const auto& x : v) out << "v " << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
        for (const auto& f : faces) {
            out << 'f';
            for (int i : f) out << ' ' << i + 1;
            out << '\n';
        }
    }
    [[nodiscard]] std::string error_of(const std::string& mesh) const {
        const Parts p = with_basal("[[basal]]\nmesh = \"" + mesh + "\"\n" + both_laws);
        return ft::input_error_of([&] { return fi::parse_case(p.text(), dir_ / "case.toml"); });
    }
    void expect_error(const std::string& mesh, const std::string& text) const {
        const std::string message = error_of(mesh);
        ft::expect_one_line_at(message, (dir_ / "case.toml").string() + ": basal[1].mesh");
        EXPECT_THAT(message, HasSubstr(text)) << message;
    }
};

/// The 3 x 3 grid of unit squares in the plane z = 0 as 9 quads, normals +z; quad (i, j) has
/// corner (i, j); vertex i + 4 j is (i, j, 0).
std::vector<frana::Vec3> grid_vertices() {
    std::vector<frana::Vec3> v;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) v.emplace_back(i, j, 0);
    return v;
}
std::vector<int> quad(int i, int j) {
    const int a = i + 4 * j;
    return {a, a + 1, a + 5, a + 4};
}
} // namespace

TEST_F(CaseTomlBasalMesh, ADiscIsReadRelativeToTheCase) {
    std::vector<std::vector<int>> faces;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) faces.push_back(quad(i, j));
    obj("floor.obj", grid_vertices(), faces);
    EXPECT_EQ(error_of("floor.obj"), ft::no_input_error);
    Parts p = with_basal("[[basal]]\nmesh = \"floor.obj\"\n" + both_laws);
    const fm::CaseSpec spec = fi::parse_case(p.text(), dir_ / "case.toml");
    const auto* mesh = std::get_if<fm::MeshWall>(&spec.basal.at(0).geometry);
    ASSERT_NE(mesh, nullptr);
    EXPECT_EQ(mesh->file, dir_ / "floor.obj");
    EXPECT_EQ(mesh->surface->area(), 9);
}

TEST_F(CaseTomlBasalMesh, HolesPiecesClosedAndDownwardSurfacesAreRefused) {
    std::vector<std::vector<int>> ring, two, down;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            if (i != 1 || j != 1) ring.push_back(quad(i, j)); // the middle square left out
            if (j != 1) two.push_back(quad(i, j));            // two strips, apart
            auto q = quad(i, j);
            down.push_back({q[0], q[3], q[2], q[1]});
        }
    obj("ring.obj", grid_vertices(), ring);
    expect_error("ring.obj", "1 component(s) with 2 rim loop(s)");
    obj("two.obj", grid_vertices(), two);
    expect_error("two.obj", "2 component(s) with 2 rim loop(s)");
    obj("down.obj", grid_vertices(), down);
    expect_error("down.obj", "reverse the triangles' orientation");
    std::vector<std::vector<int>> bad = {quad(0, 0), quad(1, 0)};
    bad[1] = {bad[1][0], bad[1][3], bad[1][2], bad[1][1]};
    obj("flipped.obj", grid_vertices(), bad);
    expect_error("flipped.obj", "not consistently oriented");
    // A closed box: no rim.
    std::vector<frana::Vec3> cube;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) cube.emplace_back(i, j, k);
    obj("cube.obj", cube,
        {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
    expect_error("cube.obj", "0 rim loop(s)");
    std::ofstream(dir_ / "broken.stl") << "solid x\nfacet nonsense\n";
    expect_error("broken.stl", "broken.stl");
}

namespace {
/// Parts with two walls, a second material, and `probes` as the [[probe]] entries.
Parts with_probes(const std::string& probes) {
    Parts p;
    p.materials += "[[material]]\nname = \"sand\"\nmodel = \"frictional\"\ndensity = 1400\n"
                   "viscosity = 1\nfriction_angle = 30\n";
    p.walls = "[[wall]]\nbox = [[0, 0, 0], [1, 1, 1]]\n"
              "[[wall]]\nplane = {point = [0, 0, 0], normal = [0, 0, 1]}\n"
              "extent = [[0, 0], [1, 1]]\n";
    p.tail = probes;
    return p;
}
} // namespace

TEST(CaseToml, ProbeDefaults) {
    const fm::CaseSpec s = parse(with_probes("[[probe]]\nname = \"x_front\"\nkind = \"front\"\n"
                                             "material = \"sand\"\n"
                                             "[[probe]]\nname = \"g\"\nkind = \"gauge\"\n"
                                             "material = \"water\"\npoint = [0.5, 0.5]\n"));
    ASSERT_EQ(s.probes.size(), 2u);
    EXPECT_EQ(s.probes[0].material, 1);
    EXPECT_EQ(s.probes[0].axis, 0);
    EXPECT_FALSE(s.probes[0].minimum);
    EXPECT_EQ(s.probes[1].radius, 2 * s.numerics.spacing);
    EXPECT_TRUE(parse(Parts{}).probes.empty());
}

TEST(CaseToml, EveryFrontAxisIsRead) {
    const char* const axes[] = {"x", "y", "z", "-x", "-y", "-z"};
    for (int k = 0; k < 6; ++k) {
        SCOPED_TRACE(axes[k]);
        const fm::CaseSpec s =
            parse(with_probes(std::string("[[probe]]\nname = \"f\"\nkind = \"front\"\n"
                                          "material = \"water\"\naxis = \"") +
                              axes[k] + "\"\n"));
        EXPECT_EQ(s.probes[0].axis, k % 3);
        EXPECT_EQ(s.probes[0].minimum, k >= 3);
    }
}

TEST(CaseToml, BadProbesNameTheKey) {
    struct Bad {
        const char* probes;
        const char* key;
        const char* says;
    };
    const Bad cases[] = {
        {"name = \"a\"\nkind = \"front\"\nmaterial = \"water\"\ncolour = 1\n", "probe[1].colour",
         "unknown key (expected one of name, kind, material, axis, point, radius, wall, line, "
         "width)"},
        {"kind = \"front\"\nmaterial = \"water\"\n", "probe[1].name", "missing required key"},
        {"name = \"\"\nkind = \"front\"\nmaterial = \"water\"\n", "probe[1].name", "is empty"},
        {"name = \"a,b\"\nkind = \"front\"\nmaterial = \"water\"\n", "probe[1].name",
         "\"a,b\" cannot be a probes.csv column (expected a name without commas, quotes or "
         "whitespace)"},
        {"name = \"my front\"\nkind = \"front\"\nmaterial = \"water\"\n", "probe[1].name",
         "cannot be a probes.csv column"},
        {"name = \"a\\\"b\"\nkind = \"front\"\nmaterial = \"water\"\n", "probe[1].name",
         "cannot be a probes.csv column"},
        {"name = \"a\\tb\"\nkind = \"front\"\nmaterial = \"water\"\n", "probe[1].name",
         "cannot be a probes.csv column"},
        {"name = \"time\"\nkind = \"volume\"\nmaterial = \"water\"\n", "probe[1].name",
         "\"time\" is the first column of probes.csv"},
        {"name = \"a\"\nmaterial = \"water\"\n", "probe[1].kind",
         "missing required key (expected one of front, gauge, force, volume, kinetic, "
         "centroid, runup)"},
        {"name = \"a\"\nkind = \"speed\"\nmaterial = \"water\"\n", "probe[1].kind",
         "unknown value \"speed\""},
        {"name = \"a\"\nkind = \"front\"\n", "probe[1].material",
         "missing required key (expected one of the declared materials: water, sand)"},
        {"name = \"a\"\nkind = \"kinetic\"\nmaterial = \"mud\"\n", "probe[1].material",
         "unknown material \"mud\" (expected one of the declared materials: water, sand)"},
        {"name = \"a\"\nkind = \"force\"\nwall = 1\nmaterial = \"water\"\n", "probe[1].material",
         "does not apply to a force probe (expected material only with kind = front, gauge, "
         "volume, kinetic, centroid, runup)"},
        {"name = \"a\"\nkind = \"gauge\"\nmaterial = \"water\"\npoint = [0, 0]\naxis = \"x\"\n",
         "probe[1].axis", "does not apply to a gauge probe (expected axis only with kind = front)"},
        {"name = \"a\"\nkind = \"front\"\nmaterial = \"water\"\npoint = [0, 0]\n", "probe[1].point",
         "does not apply to a front probe"},
        {"name = \"a\"\nkind = \"volume\"\nmaterial = \"water\"\nradius = 0.1\n", "probe[1].radius",
         "does not apply to a volume probe"},
        {"name = \"a\"\nkind = \"centroid\"\nmaterial = \"water\"\nwall = 1\n", "probe[1].wall",
         "does not apply to a centroid probe"},
        {"name = \"a\"\nkind = \"front\"\nmaterial = \"water\"\naxis = \"w\"\n", "probe[1].axis",
         "unknown value \"w\" (expected one of x, y, z, -x, -y, -z)"},
        {"name = \"a\"\nkind = \"front\"\nmaterial = \"water\"\naxis = 1\n", "probe[1].axis",
         "is an integer"},
        {"name = \"a\"\nkind = \"gauge\"\nmaterial = \"water\"\n", "probe[1].point",
         "missing required key (expected an array [x, y] of 2 numbers)"},
        {"name = \"a\"\nkind = \"gauge\"\nmaterial = \"water\"\npoint = [0, 0, 0]\n",
         "probe[1].point", "has 3 elements"},
        {"name = \"a\"\nkind = \"gauge\"\nmaterial = \"water\"\npoint = [0, nan]\n",
         "probe[1].point[2]", "not finite"},
        {"name = \"a\"\nkind = \"gauge\"\nmaterial = \"water\"\npoint = [0, 0]\nradius = 0\n",
         "probe[1].radius", "0 is out of range (expected a number > 0)"},
        {"name = \"a\"\nkind = \"force\"\n", "probe[1].wall", "missing required key"},
        {"name = \"a\"\nkind = \"force\"\nwall = 0\n", "probe[1].wall",
         "0 is out of range (expected an integer in [1, 2])"},
        {"name = \"a\"\nkind = \"force\"\nwall = 3\n", "probe[1].wall", "3 is too large"},
        {"name = \"a\"\nkind = \"force\"\nwall = 1.0\n", "probe[1].wall", "is a float"},
    };
    for (const Bad& bad : cases) {
        SCOPED_TRACE(bad.probes);
        const std::string message = error_of(with_probes(std::string("[[probe]]\n") + bad.probes));
        expect_error_at(message, bad.key);
        EXPECT_THAT(message, HasSubstr(bad.says));
    }
}

TEST(CaseToml, ProbeNamesAndColumnsAreUnique) {
    const std::string front = "kind = \"front\"\nmaterial = \"water\"\n";
    std::string message = error_of(
        with_probes("[[probe]]\nname = \"a\"\n" + front + "[[probe]]\nname = \"a\"\n" + front));
    expect_error_at(message, "probe[2].name");
    EXPECT_THAT(message, HasSubstr("probe \"a\" is declared twice (first as probe[1])"));
    // The first column of a force probe "F" is F.x: no other probe may be called that.
    message = error_of(with_probes("[[probe]]\nname = \"F\"\nkind = \"force\"\nwall = 1\n"
                                   "[[probe]]\nname = \"F.x\"\n" +
                                   front));
    expect_error_at(message, "probe[2].name");
    EXPECT_THAT(message, HasSubstr("column \"F.x\" is also a column of probe[1] \"F\""));
    message = error_of(with_probes("[[probe]]\nname = \"c.z\"\n" + front +
                                   "[[probe]]\nname = \"c\"\nkind = \"centroid\"\n"
                                   "material = \"water\"\n"));
    expect_error_at(message, "probe[2].name");
    // A name with a dot that clashes with no column is fine.
    const fm::CaseSpec s = parse(with_probes("[[probe]]\nname = \"F.x\"\n" + front +
                                             "[[probe]]\nname = \"G\"\nkind = \"centroid\"\n"
                                             "material = \"water\"\n"));
    EXPECT_EQ(s.probes.size(), 2u);
}

TEST(CaseToml, ForceProbeNeedsADeclaredWall) {
    Parts p;
    p.tail = "[[probe]]\nname = \"F\"\nkind = \"force\"\nwall = 1\n";
    EXPECT_EQ(error_of(p), case_file.string() +
                               ": probe[1].wall: the case declares no [[wall]] (expected the "
                               "1-based index of a [[wall]])");
    p.tail.clear();
    p.top = "probe = 3\n";
    EXPECT_EQ(error_of(p), case_file.string() +
                               ": probe: is an integer (expected an array of tables [[probe]])");
}

// --- [resolution] ------------------------------------------------------------------------------

namespace {

/// Parts whose [resolution] section is `resolution` (after the blocks).
Parts with_resolutions(const std::string& resolution) {
    Parts p;
    p.time = "dt = 1e-3\n";
    p.tail = "[resolution]\n" + resolution;
    return p;
}

const std::string quick_and_paper = "quick = {spacing = 0.025, dt = 2.5e-3}\n"
                                    "paper = {spacing = 0.01, dt = 5e-4, dt_max = 5e-4, end = 2}\n";

std::string error_at_resolution(const Parts& p, const std::string& resolution) {
    return ft::input_error_of([&] { return fi::parse_case(p.text(), case_file, resolution); });
}

} // namespace

TEST(CaseTomlResolution, TheChosenOneOverridesNumericsAndTime) {
    const Parts p = with_resolutions(quick_and_paper);
    const fm::CaseSpec paper = fi::parse_case(p.text(), case_file, "paper");
    EXPECT_EQ(paper.resolution, "paper");
    EXPECT_EQ(paper.numerics.spacing, 0.01);
    EXPECT_EQ(paper.time.dt, 5e-4);
    EXPECT_EQ(paper.time.dt_max, 5e-4);
    EXPECT_EQ(paper.time.end, 2);
    const fm::CaseSpec quick = fi::parse_case(p.text(), case_file, "quick");
    EXPECT_EQ(quick.resolution, "quick");
    EXPECT_EQ(quick.numerics.spacing, 0.025);
    EXPECT_EQ(quick.time.dt, 2.5e-3);
    EXPECT_EQ(quick.time.dt_max, fm::TimeSpec{}.dt_max); // not overridden: [time]'s (the default)
    EXPECT_EQ(quick.time.end, fm::TimeSpec{}.end);
    ASSERT_EQ(quick.resolutions.size(), 2U);
    EXPECT_EQ(quick.resolutions[0].name, "quick");
    EXPECT_EQ(quick.resolutions[1].name, "paper");
    EXPECT_EQ(quick.resolutions[1].dt_max, 5e-4);
    EXPECT_FALSE(quick.resolutions[0].dt_max);
    // What depends on the spacing follows the resolution: a gauge's default radius is 2 h.
    Parts g = with_resolutions(quick_and_paper);
    g.tail = "[[probe]]\nname = \"g\"\nkind = \"gauge\"\nmaterial = \"water\"\npoint = [0, 0]\n" +
             g.tail;
    EXPECT_EQ(fi::parse_case(g.text(), case_file, "quick").probes[0].radius, 0.05);
}

TEST(CaseTomlResolution, WithoutTheFlagTheDefaultElseTheFirstListed) {
    // First in the file, not first in alphabetical order (a TOML table sorts its keys).
    const Parts first = with_resolutions("zfine = {spacing = 0.01}\ncoarse = {spacing = 0.02}\n");
    const fm::CaseSpec s = parse(first);
    EXPECT_EQ(s.resolution, "zfine");
    EXPECT_EQ(s.numerics.spacing, 0.01);
    ASSERT_EQ(s.resolutions.size(), 2U);
    EXPECT_EQ(s.resolutions[0].name, "zfine");

    const fm::CaseSpec d =
        parse(with_resolutions("default = \"coarse\"\nzfine = {spacing = 0.01}\ncoarse = "
                               "{spacing = 0.02}\n"));
    EXPECT_EQ(d.resolution, "coarse");
    EXPECT_EQ(d.numerics.spacing, 0.02);

    // Sub-tables [resolution.NAME] are read the same way, in the order of the file.
    Parts headers;
    headers.tail = "[resolution.zz]\ndt = 2e-3\n[resolution.aa]\nspacing = 0.02\n";
    const fm::CaseSpec h = parse(headers);
    EXPECT_EQ(h.resolution, "zz");
    EXPECT_EQ(h.time.dt, 2e-3);
    EXPECT_EQ(h.numerics.spacing, 0.01); // zz gives no spacing: [numerics]'
}

TEST(CaseTomlResolution, OverriddenKeysMayBeLeftOutOfNumericsAndTime) {
    Parts p = with_resolutions(quick_and_paper);
    p.time.clear();
    p.numerics = "alpha = 1.3\n";
    const fm::CaseSpec s = parse(p);
    EXPECT_EQ(s.numerics.spacing, 0.025);
    EXPECT_EQ(s.numerics.alpha, 1.3);
    // No [numerics] at all.
    const std::string text = "[case]\nname = \"t\"\n" + p.materials + p.blocks + p.tail;
    EXPECT_EQ(fi::parse_case(text, case_file, "paper").numerics.spacing, 0.01);
}

TEST(CaseTomlResolution, ACaseWithoutResolutionIsUnchanged) {
    const fm::CaseSpec s = parse(Parts{});
    EXPECT_TRUE(s.resolution.empty());
    EXPECT_TRUE(s.resolutions.empty());
    EXPECT_EQ(s.numerics.spacing, 0.01);
}

TEST(CaseTomlResolution, EveryBadEntryNamesItsKey) {
    struct Bad {
        const char* resolution;
        const char* key;
        const char* words;
    };
    const Bad cases[] = {
        {"quick = {spacing = 0}\n", "resolution.quick.spacing", "out of range"},
        {"quick = {spacing = \"fine\"}\n", "resolution.quick.spacing", "is a string"},
        {"quick = {dt = -1e-3}\n", "resolution.quick.dt", "out of range"},
        {"quick = {dt_max = 0}\n", "resolution.quick.dt_max", "out of range"},
        {"quick = {end = 0}\n", "resolution.quick.end", "out of range"},
        {"quick = {end = nan}\n", "resolution.quick.end", "not finite"},
        {"quick = {dt = 1e-3, dt_max = 5e-4}\n", "resolution.quick.dt_max",
         "smaller than dt = 0.001 (resolution.quick.dt)"},
        {"quick = {dt_max = 5e-4}\n", "resolution.quick.dt_max",
         "smaller than dt = 0.001 (time.dt)"},
        {"quick = {dt = 0.05}\n", "resolution.quick.dt",
         "larger than time.dt_max = 0.01 (the default)"},
        {"quick = {spacing = 0.02, spcing = 0.01}\n", "resolution.quick.spcing",
         "unknown key (expected one of spacing, dt, dt_max, end)"},
        {"quick = 0.02\n", "resolution.quick", "is a float (expected a table)"},
        {"default = \"fine\"\nquick = {}\npaper = {}\n", "resolution.default",
         "unknown resolution \"fine\" (expected the name of a listed resolution: one of quick, "
         "paper)"},
        {"default = 1\nquick = {}\n", "resolution.default", "is an integer"},
        {"default = \"quick\"\n", "resolution", "lists no resolution"},
        {"", "resolution", "lists no resolution"},
    };
    for (const Bad& bad : cases) {
        SCOPED_TRACE(bad.resolution);
        const std::string message = error_of(with_resolutions(bad.resolution));
        expect_error_at(message, bad.key);
        EXPECT_THAT(message, HasSubstr(bad.words));
    }
    // Every resolution is checked, not only the one chosen.
    const std::string message = error_at_resolution(
        with_resolutions("quick = {spacing = 0.02}\npaper = {end = -1}\n"), "quick");
    expect_error_at(message, "resolution.paper.end");
    // A resolution without a spacing needs the one of [numerics].
    Parts p = with_resolutions("quick = {spacing = 0.02}\npaper = {dt = 1e-3}\n");
    p.numerics = "alpha = 1.4\n";
    EXPECT_EQ(error_of(p), case_file.string() +
                               ": resolution.paper: gives no spacing, and [numerics] gives none "
                               "either (expected spacing = h in resolution.paper, or "
                               "numerics.spacing)");
    // [time] itself, where no resolution overrides dt or dt_max, is checked as without them.
    Parts t = with_resolutions("quick = {spacing = 0.02}\n");
    t.time = "dt = 1e-3\ndt_max = 5e-4\n";
    expect_error_at(error_of(t), "time.dt_max");
    t.tail = "[resolution]\nquick = {dt_max = 1e-3}\n";
    EXPECT_EQ(error_of(t), ft::no_input_error);
    // The block-size check uses the chosen spacing.
    expect_error_at(error_at_resolution(with_resolutions("quick = {spacing = 0.06}\n"), "quick"),
                    "block[1]");
}

TEST(CaseTomlResolution, TheFlagMustNameAListedResolution) {
    EXPECT_EQ(error_at_resolution(with_resolutions(quick_and_paper), "fine"),
              case_file.string() +
                  ": --resolution: unknown resolution \"fine\" (expected one of quick, paper)");
    const std::string message = error_at_resolution(Parts{}, "quick");
    expect_error_at(message, "--resolution");
    EXPECT_THAT(message, HasSubstr("\"quick\" asked for, but the case has no [resolution]"));
}

namespace {
const std::string gis_case = "[case]\nname = \"g\"\n"
                             "[[material]]\nname = \"rock\"\nmodel = \"newtonian\"\n"
                             "density = 2500\nviscosity = 1\n"
                             "[gis]\ndem = \"dem.tif\"\ncrs = \"EPSG:32633\"\n";
} // namespace

TEST(CaseTomlResolution, GisSpacingAgreesOrComesFromTheResolution) {
    // No gis.spacing: every resolution gives it, and it is the [gis] grid's spacing too.
    const std::string from_resolution =
        gis_case + "[resolution]\nquick = {spacing = 20}\npaper = {spacing = 5, dt = 1e-3}\n";
    const fm::CaseSpec paper = fi::parse_case(from_resolution, case_file, "paper");
    ASSERT_TRUE(paper.gis);
    EXPECT_EQ(paper.gis->spacing, 5);
    EXPECT_EQ(paper.numerics.spacing, 5);
    EXPECT_EQ(fi::parse_case(from_resolution, case_file).gis->spacing, 20);
    // gis.spacing given: a resolution may change the time step only, or repeat the spacing.
    const std::string with_spacing = gis_case + "spacing = 10\n";
    const fm::CaseSpec s = fi::parse_case(
        with_spacing + "[resolution]\nquick = {dt = 5e-3, spacing = 10}\n", case_file);
    EXPECT_EQ(s.gis->spacing, 10);
    EXPECT_EQ(s.time.dt, 5e-3);
    const std::string file = case_file.string() + ": ";
    EXPECT_THAT(error_of(with_spacing + "[resolution]\nquick = {spacing = 5}\n"),
                StartsWith(file + "resolution.quick.spacing: 5 differs from gis.spacing = 10"));
    // No gis.spacing and a resolution without one: gis.spacing is required as without them.
    EXPECT_THAT(error_of(gis_case + "[resolution]\nquick = {spacing = 5}\npaper = {dt = 1e-3}\n"),
                StartsWith(file + "gis.spacing: missing required key"));
}

// --- water materials and runup probes ----------------------------------------------------------

TEST(CaseToml, WaterKeyMarksAMaterial) {
    Parts p;
    EXPECT_FALSE(parse(p).materials[0].water); // default: not water
    p.materials += "water = true\n";
    p.materials += "[[material]]\nname = \"mud\"\nmodel = \"bingham\"\ndensity = 1800\n"
                   "viscosity = 10\nyield_stress = 100\nwater = false\n";
    const fm::CaseSpec s = parse(p);
    EXPECT_TRUE(s.materials[0].water);
    EXPECT_FALSE(s.materials[1].water);
    EXPECT_TRUE(s.materials.has_water());
}

TEST(CaseToml, BadWaterValueNamesTheKey) {
    Parts p;
    p.materials += "water = 3\n";
    const std::string message = error_of(p);
    expect_error_at(message, "material[1].water");
    EXPECT_THAT(message, HasSubstr("is an integer (expected true or false)"));
    p = Parts{};
    p.materials += "water = \"yes\"\n";
    expect_error_at(error_of(p), "material[1].water");
}

namespace {
/// A [gis] case whose reservoir is filled with material "lake"; `lake_water` is its water
/// line ("" for none).
std::string reservoir_case(const std::string& lake_water) {
    return "[case]\nname = \"valley\"\n"
           "[[material]]\nname = \"rock\"\nmodel = \"frictional\"\ndensity = 2500\n"
           "viscosity = 1\nfriction_angle = 30\n"
           "[[material]]\nname = \"lake\"\nmodel = \"newtonian\"\ndensity = 1000\n"
           "viscosity = 1e-3\n" +
           lake_water +
           "[gis]\ndem = \"dem.tif\"\ncrs = \"EPSG:32633\"\nspacing = 10\n"
           "[[gis.release]]\nmaterial = \"rock\"\nrupture = \"rupture.tif\"\n"
           "[[gis.reservoir]]\nmaterial = \"lake\"\nlevel = 722.5\nseed = [1, 2]\n"
           "[[basal]]\nsurface = \"gis\"\n"
           "slip = [{material = \"rock\", h_slip = 0.5, friction_angle = 25}]\n";
}
} // namespace

TEST(CaseToml, ReservoirMaterialIsWater) {
    for (const char* line : {"", "water = true\n"}) {
        const fm::CaseSpec s = fi::parse_case(reservoir_case(line), case_file);
        EXPECT_FALSE(s.materials[0].water) << line;
        EXPECT_TRUE(s.materials[1].water) << line;
    }
    const std::string message = error_of(reservoir_case("water = false\n"));
    expect_error_at(message, "gis.reservoir[1].material");
    EXPECT_THAT(message, HasSubstr("material \"lake\" fills a reservoir, but material[2].water "
                                   "is false"));
}

namespace {
/// Parts with water as water, sand, a floor plane as [[basal]], and `probes`.
Parts with_runup(const std::string& probes, bool basal = true) {
    Parts p;
    p.materials += "water = true\n[[material]]\nname = \"sand\"\nmodel = \"frictional\"\n"
                   "density = 1400\nviscosity = 1\nfriction_angle = 30\n";
    if (basal)
        p.tail = "[[basal]]\nplane = {point = [0, 0, 0], normal = [0, 0, 1]}\n"
                 "extent = [[0, 0], [1, 1]]\n"
                 "slip = [{material = \"sand\", h_slip = 0, friction_angle = 0}, "
                 "{material = \"water\", h_slip = 0, friction_angle = 0}]\n";
    p.tail += probes;
    return p;
}
} // namespace

TEST(CaseToml, RunupProbeIsRead) {
    const fm::CaseSpec s =
        parse(with_runup("[[probe]]\nname = \"R\"\nkind = \"runup\"\nmaterial = \"water\"\n"
                         "line = [[0.1, 0.2], [0.9, 0.25]]\nwidth = 0.05\n"
                         "[[probe]]\nname = \"R2\"\nkind = \"runup\"\nmaterial = \"water\"\n"
                         "line = [[0, 0], [1, 0]]\n"));
    ASSERT_EQ(s.probes.size(), 2u);
    const fm::ProbeSpec& r = s.probes[0];
    EXPECT_EQ(r.kind, fm::ProbeKind::runup);
    EXPECT_EQ(r.material, 0);
    EXPECT_EQ(r.line[0][0], 0.1);
    EXPECT_EQ(r.line[0][1], 0.2);
    EXPECT_EQ(r.line[1][0], 0.9);
    EXPECT_EQ(r.line[1][1], 0.25);
    EXPECT_EQ(r.width, 0.05);
    EXPECT_EQ(s.probes[1].width, s.numerics.spacing); // default: h
    EXPECT_EQ(fm::column_names(r), std::vector<std::string>{"R"});
}

TEST(CaseToml, BadRunupProbesNameTheKey) {
    struct Bad {
        const char* probe;
        const char* key;
        const char* says;
    };
    const std::string head = "name = \"R\"\nkind = \"runup\"\n";
    const Bad cases[] = {
        {"material = \"water\"\n", "probe[1].line",
         "missing required key (expected [[x0, y0], [x1, y1]]"},
        {"material = \"water\"\nline = [[0, 0], [1, 0], [2, 0]]\n", "probe[1].line",
         "has 3 points (expected [[x0, y0], [x1, y1]]"},
        {"material = \"water\"\nline = [[0, 0]]\n", "probe[1].line", "has 1 point ("},
        {"material = \"water\"\nline = [0, 0]\n", "probe[1].line[1]", "is an integer"},
        {"material = \"water\"\nline = [[0, 0], [1, 0, 0]]\n", "probe[1].line[2]",
         "has 3 elements"},
        {"material = \"water\"\nline = \"diagonal\"\n", "probe[1].line", "is a string"},
        {"material = \"water\"\nline = [[0, 0], [1, 0]]\nwidth = 0\n", "probe[1].width",
         "0 is out of range (expected a number > 0)"},
        {"material = \"water\"\nline = [[0, 0], [1, 0]]\nwidth = -0.1\n", "probe[1].width",
         "out of range"},
        {"material = \"sand\"\nline = [[0, 0], [1, 0]]\n", "probe[1].material",
         "material \"sand\" is not water (expected a material with water = true"},
        {"line = [[0, 0], [1, 0]]\n", "probe[1].material", "missing required key"},
    };
    for (const Bad& bad : cases) {
        SCOPED_TRACE(bad.probe);
        const std::string message =
            error_of(with_runup("[[probe]]\n" + head + std::string(bad.probe)));
        expect_error_at(message, bad.key);
        EXPECT_THAT(message, HasSubstr(bad.says));
    }
    // Line and width belong to runup probes only; a runup probe needs a sliding surface.
    std::string message = error_of(with_runup(
        "[[probe]]\nname = \"g\"\nkind = \"gauge\"\nmaterial = \"water\"\npoint = [0, 0]\n"
        "width = 0.1\n"));
    expect_error_at(message, "probe[1].width");
    EXPECT_THAT(message, HasSubstr("width only with kind = runup"));
    message = error_of(with_runup(
        "[[probe]]\n" + head + "material = \"water\"\nline = [[0, 0], [1, 0]]\n", false));
    expect_error_at(message, "probe[1].kind");
    EXPECT_THAT(message, HasSubstr("the case has no [[basal]]"));
}

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error_message.hpp"
#include "common/test_folder.hpp"
#include "core/error.hpp"
#include "io/gis_h5.hpp"
#include "io/state_h5.hpp"
#include "io/vtk_output.hpp"

namespace fi = frana::io;
namespace fm = frana::model;
using frana::real;

class GisH5 : public frana::test::TestFolder {};

TEST_F(GisH5, GeoreferencedDataRoundTripsBesideTheState) {
    fm::ParticleCloud cloud;
    fm::NodeInit node;
    node.position = {1, 2, 3};
    node.material = 0;
    cloud.add(node);
    fi::StateHeader header;
    header.case_name = "gis";
    header.crs_wkt = "PROJCRS[\"WGS 84 / UTM zone 33N\"]";
    header.origin = {600000.5, 5100000.25, 0};
    header.material_names = {"rock"};

    std::vector<real> terrain = {1, 2, 3, 4, 5, NAN};
    std::vector<real> sliding = {0.5, 2, 3, 4, 5, NAN};
    fi::GisData data;
    data.terrain = fm::HeightField(0, 0, 5, 3, 2, terrain);
    data.sliding_surface = fm::HeightField(0, 0, 5, 3, 2, sliding);
    data.bodies = {{"slide", "rock", "release", 314159.3, 317000},
                   {"lake", "water", "reservoir", 5e5, 4.99e5}};
    data.observations.trimline = {{{0, 0}, {10, 5}}, {{1, 1}, {2, 2}, {3, 1}}};
    data.observations.deposit = {{{0, 0}, {10, 0}, {10, 10}, {0, 0}}};
    data.observations.figures = {{"runout_length", 2000}, {"duration", 45}};
    data.observations.source = "a survey";

    const auto file = dir_ / "case.h5";
    fi::write_state(file, header, cloud);
    fi::append_gis_data(file, data);

    const fi::State state = fi::read_state(file); // the state reader ignores /gis
    EXPECT_EQ(state.header, header);
    const fi::GisData back = fi::read_gis_data(file);
    EXPECT_EQ(back.terrain.nx(), 3);
    EXPECT_EQ(back.terrain.ny(), 2);
    EXPECT_EQ(back.terrain.spacing(), 5);
    for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(back.terrain.values()[k], terrain[k]);
        EXPECT_EQ(back.sliding_surface.values()[k], sliding[k]);
    }
    EXPECT_TRUE(std::isnan(back.terrain.values()[5]));
    EXPECT_EQ(back.bodies, data.bodies);
    EXPECT_EQ(back.observations, data.observations);
}

TEST_F(GisH5, AStateWithoutGisDataIsAClearError) {
    fm::ParticleCloud cloud;
    fi::StateHeader header;
    const auto file = dir_ / "plain.h5";
    fi::write_state(file, header, cloud);
    EXPECT_EQ(frana::test::input_error_of([&] { return fi::read_gis_data(file); }),
              file.string() + ": cannot read /gis");
}

TEST_F(GisH5, InitialVtuCarriesTheOriginAndCrs) {
    fm::ParticleCloud cloud;
    fm::NodeInit node;
    node.position = {1, 2, 3};
    node.material = 0;
    cloud.add(node);
    const frana::mesh::TetMesh mesh;
    const auto file = dir_ / "initial.vtu";
    fi::write_vtu(file, cloud, mesh, 0.0, {{600000.5, 5100000.25, 0}, "PROJCRS[\"x\"]"});
    const fi::VtuContents back = fi::read_vtu(file);
    EXPECT_EQ(back.georeference.origin[0], 600000.5);
    EXPECT_EQ(back.georeference.origin[1], 5100000.25);
    EXPECT_EQ(back.georeference.crs_wkt, "PROJCRS[\"x\"]");
    fi::write_vtu(file, cloud, mesh, 0.0); // a local case has none
    EXPECT_TRUE(fi::read_vtu(file).georeference.crs_wkt.empty());
}

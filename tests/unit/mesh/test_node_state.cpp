#include <gtest/gtest.h>

#include "mesh/TetMesh.hpp"
#include "mesh/boundary.hpp"
#include "model/ParticleCloud.hpp"

namespace {

using frana::real;
using frana::Vec3;
namespace model = frana::model;

// A particle that leaves the mesh keeps the nodal volume it had in it (the volume it carries in
// flight); the nodes of the kept tet get a quarter of its volume each.
TEST(NodeState, IsolatedParticleKeepsItsNodalVolume) {
    model::ParticleCloud cloud;
    const Vec3 corners[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5}};
    for (const Vec3& x : corners) {
        model::NodeInit n;
        n.position = x;
        n.material = 0;
        n.volume = 0.7;
        cloud.add(n);
    }
    frana::mesh::TetMesh mesh;
    mesh.tets = {{0, 1, 2, 3}};
    mesh.kept = {0};
    frana::mesh::update_node_state(mesh, cloud);
    for (int i = 0; i < 4; ++i) {
        EXPECT_DOUBLE_EQ(cloud.volume()[i], 1.0 / 24) << i;
        EXPECT_FALSE(cloud.has(i, model::NodeFlag::isolated));
    }
    EXPECT_TRUE(cloud.has(4, model::NodeFlag::isolated));
    EXPECT_DOUBLE_EQ(cloud.volume()[4], 0.7);
    // Node 3 leaves the mesh too: it flies with the quarter it had.
    mesh.kept.clear();
    frana::mesh::update_node_state(mesh, cloud);
    EXPECT_TRUE(cloud.has(3, model::NodeFlag::isolated));
    EXPECT_DOUBLE_EQ(cloud.volume()[3], 1.0 / 24);
}

} // namespace

include(GoogleTest)

# What the unit and verification tests share (tests/common): the InputError message checks,
# the case builders, the tank driver, the case runner, the test folders and the tolerances.
# Its headers are included as "common/...".
file(GLOB FRANA_TEST_COMMON_SOURCES CONFIGURE_DEPENDS common/*.cpp)
add_library(frana_test_common STATIC ${FRANA_TEST_COMMON_SOURCES})
target_include_directories(frana_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frana_test_common PUBLIC frana_lib GTest::gtest)
target_compile_definitions(frana_test_common PUBLIC
  FRANA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FRANA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

# Unit tests (label `unit`, seconds): one executable, the tree mirrors src/.
file(GLOB_RECURSE FRANA_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(frana_unit_tests ${FRANA_UNIT_TESTS})
# The io tests read and corrupt HDF5 files directly, as src/io does; the gis tests make their
# rasters and vector files with GDAL, as gis/ reads them.
target_link_libraries(frana_unit_tests PRIVATE frana_test_common frana_lib frana_gis frana_post
                      GTest::gtest_main nlohmann_json::nlohmann_json frana_hdf5 GDAL::GDAL)
gtest_discover_tests(frana_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The module order and the third-party walls of CMakeLists.txt, on the sources' includes; the
# self-test makes sure the check still finds what it is for.
add_test(NAME build.layering
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME build.layering_self_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh --self-test)
set_tests_properties(build.layering build.layering_self_test PROPERTIES LABELS unit)

# Command-line behaviour (label `unit`): the executable on good and bad input.
add_test(NAME cli.version COMMAND frana --version)
set_tests_properties(cli.version PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "frana 0\\.")
add_test(NAME cli.info_dambreak COMMAND frana info ${PROJECT_SOURCE_DIR}/cases/lab/dambreak/case.toml)
set_tests_properties(cli.info_dambreak PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "kept tets")
add_test(NAME cli.info_obstacle COMMAND frana info ${PROJECT_SOURCE_DIR}/cases/lab/obstacle/case.toml)
set_tests_properties(cli.info_obstacle PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "wall\\[2\\] mesh .*obstacle.stl: 12 triangles, closed")
add_test(NAME cli.bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh $<TARGET_FILE:frana>
                 ${CMAKE_CURRENT_BINARY_DIR}/output/cli_bad_input)
set_tests_properties(cli.bad_input PROPERTIES LABELS unit)
add_test(NAME cli.prepare_dambreak
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/prepare.sh $<TARGET_FILE:frana>
                 ${PROJECT_SOURCE_DIR}/cases/lab/dambreak/case.toml ${CMAKE_CURRENT_BINARY_DIR}/output/cli_prepare)
set_tests_properties(cli.prepare_dambreak PROPERTIES LABELS unit)
add_test(NAME cli.run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run.sh $<TARGET_FILE:frana>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/output/cli_run)
set_tests_properties(cli.run PROPERTIES LABELS unit)
add_test(NAME cli.mesh_wall
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mesh_wall.sh $<TARGET_FILE:frana>
                 ${CMAKE_CURRENT_BINARY_DIR}/output/cli_mesh_wall)
set_tests_properties(cli.mesh_wall PROPERTIES LABELS unit)
add_test(NAME cli.gis_prepare
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/gis_prepare.sh $<TARGET_FILE:frana>
                 ${CMAKE_CURRENT_BINARY_DIR}/output/cli_gis_prepare)
set_tests_properties(cli.gis_prepare PROPERTIES LABELS unit)
add_test(NAME cli.gis_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/gis_run.sh $<TARGET_FILE:frana>
                 ${CMAKE_CURRENT_BINARY_DIR}/output/cli_gis_run)
set_tests_properties(cli.gis_run PROPERTIES LABELS unit)
add_test(NAME cli.post
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/post.sh $<TARGET_FILE:frana>
                 $<TARGET_FILE:frana_unit_tests> ${CMAKE_CURRENT_BINARY_DIR}/output/cli_post)
set_tests_properties(cli.post PROPERTIES LABELS unit)
add_test(NAME cli.resolution
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resolution.sh $<TARGET_FILE:frana>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/output/cli_resolution)
set_tests_properties(cli.resolution PROPERTIES LABELS unit)

add_test(NAME cli.restart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/restart.sh $<TARGET_FILE:frana>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/output/cli_restart)
# About 30 s in Release; a dozen runs of the case, about 15 times slower under the sanitizers.
if(FRANA_SANITIZE)
  set_tests_properties(cli.restart PROPERTIES LABELS unit TIMEOUT 1500)
else()
  set_tests_properties(cli.restart PROPERTIES LABELS unit TIMEOUT 300)
endif()

# Fuzzing (tests/fuzz): libFuzzer harnesses built with clang in a folder of their own; a few
# seconds per harness in the normal suite, ten minutes each in `nightly`. Skipped (exit 77)
# where clang-14 / libFuzzer are missing.
add_test(NAME fuzz.smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 10 ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz.smoke PROPERTIES LABELS unit TIMEOUT 900 SKIP_RETURN_CODE 77
                     RESOURCE_LOCK frana_fuzz)
add_test(NAME fuzz.nightly
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 600 ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz.nightly PROPERTIES LABELS nightly TIMEOUT 3600 SKIP_RETURN_CODE 77
                     RESOURCE_LOCK frana_fuzz)

# Verification (label `verification`, minutes): exact and manufactured solutions, lab cases.
file(GLOB FRANA_VERIFICATION_TESTS CONFIGURE_DEPENDS verification/*.cpp)
add_executable(frana_verification_tests ${FRANA_VERIFICATION_TESTS})
target_link_libraries(frana_verification_tests PRIVATE frana_test_common frana_lib
                      GTest::gtest_main)
# Suites named *Nightly run longer than the normal suite allows: label `nightly` instead.
gtest_discover_tests(frana_verification_tests TEST_FILTER "-*Nightly.*"
                     PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)
gtest_discover_tests(frana_verification_tests TEST_FILTER "*Nightly.*"
                     PROPERTIES LABELS nightly TIMEOUT 3600 DISCOVERY_TIMEOUT 60)

# The historical cases (cases/vajont, frank, cougar) as a user runs them: prepare, run and
# post at the `smoke` resolution (a few seconds of the event; label verification), and the
# `quick` resolution to the end against the figures of the case's README (expected.toml;
# label nightly). Their rasters are what their generators write (label unit).
add_test(NAME cli.terrain_generators
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/terrain_generators.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/output/cli_terrain_generators)
set_tests_properties(cli.terrain_generators PROPERTIES LABELS unit)
foreach(event_probe vajont:rock_centroid frank:c_rock cougar:c)
  string(REPLACE ":" ";" pair ${event_probe})
  list(GET pair 0 event)
  list(GET pair 1 centroid)
  add_test(NAME event.${event}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/event.sh $<TARGET_FILE:frana>
                   ${PROJECT_SOURCE_DIR}/cases/${event}/case.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/output/event_${event} smoke ${centroid})
  set_tests_properties(event.${event} PROPERTIES LABELS verification TIMEOUT 600)
  add_test(NAME event.${event}_quick
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/event.sh $<TARGET_FILE:frana>
                   ${PROJECT_SOURCE_DIR}/cases/${event}/case.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/output/event_${event}_quick quick ${centroid}
                   ${PROJECT_SOURCE_DIR}/cases/${event}/expected.toml)
  set_tests_properties(event.${event}_quick PROPERTIES LABELS nightly TIMEOUT 3600)
endforeach()

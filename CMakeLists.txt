cmake_minimum_required(VERSION 3.25)
project(frana VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "3D Particle Finite Element simulator of flow-like landslides and the waves they raise")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FRANA_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(FRANA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FRANA_NATIVE "Optimise for the build machine (-march=native)" ON)
option(FRANA_BUILD_TESTS "Build the test suite" ON)
option(FRANA_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FranaDependencies)

# Warnings apply to our own targets only; third-party headers are included as SYSTEM.
add_library(frana_warnings INTERFACE)
target_compile_options(frana_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${FRANA_WERROR}>:-Werror>
                       # GCC < 12.3 reports false positives inside Eigen's AVX-512 reductions
                       # (GCC bug 105593).
                       $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,12.3>>:-Wno-maybe-uninitialized>)
if(FRANA_SANITIZE)
  target_compile_options(frana_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(frana_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(FRANA_NATIVE AND NOT FRANA_SANITIZE)
  target_compile_options(frana_warnings INTERFACE -march=native)
endif()

configure_file(src/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/frana/version.hpp @ONLY)

# --- the solver library: one target per module ------------------------------------------------
# The modules depend one way: core -> model -> mesh -> fem -> solve -> io -> sim -> app (io needs
# only core, model and mesh; gis/ and postprocess/ use core, model and io). Each links PUBLIC the
# lower modules it includes, nothing above it. Every module shares the include directory src/,
# so the test build.layering (tests/check_layering.sh) is what holds the order: it fails on an
# include of a higher module, and on a third-party header outside the modules that link that
# library PRIVATE (CGAL: mesh; HDF5, VTK: io, postprocess; GDAL, PROJ: gis, postprocess;
# hypre, SuiteSparse: solve).
#
# frana_module(NAME [DEPENDS module...]): the library frana_NAME of src/NAME/*.cpp.
function(frana_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DEPENDS")
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(frana_${name} ${sources})
  list(TRANSFORM arg_DEPENDS PREPEND frana_)
  # Every module is compiled with OpenMP, as the one library was: Eigen's inline templates
  # (the parallel sparse products of the CG solvers) must be instantiated the same way in all
  # of them, whichever copy the linker keeps.
  target_link_libraries(frana_${name} PUBLIC ${arg_DEPENDS} PRIVATE OpenMP::OpenMP_CXX)
endfunction()

frana_module(core)
target_include_directories(frana_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                                             ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(frana_core PUBLIC Eigen3::Eigen fmt::fmt TBB::tbb TBB::tbbmalloc
                                        frana_warnings)
frana_module(model DEPENDS core)
frana_module(mesh DEPENDS core model)
target_link_libraries(frana_mesh PRIVATE CGAL::CGAL CGAL::TBB_support)
frana_module(fem DEPENDS core model mesh)
frana_module(solve DEPENDS core model mesh fem)
target_link_libraries(frana_solve PRIVATE frana_suitesparse frana_hypre)
frana_module(io DEPENDS core model mesh)
target_link_libraries(frana_io PRIVATE tomlplusplus::tomlplusplus frana_hdf5 ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS frana_io MODULES ${VTK_LIBRARIES})
frana_module(sim DEPENDS core model mesh fem solve io)
target_link_libraries(frana_sim PRIVATE nlohmann_json::nlohmann_json)

# All of the solver's modules, for the tests and benchmarks.
add_library(frana_lib INTERFACE)
add_library(frana::frana ALIAS frana_lib)
target_link_libraries(frana_lib INTERFACE frana_core frana_model frana_mesh frana_fem frana_solve
                                          frana_io frana_sim)

# --- GIS pre-processor -------------------------------------------------------------------------
file(GLOB FRANA_GIS_SOURCES CONFIGURE_DEPENDS gis/*.cpp)
add_library(frana_gis ${FRANA_GIS_SOURCES})
target_include_directories(frana_gis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frana_gis PUBLIC frana_core frana_model frana_io
                      PRIVATE GDAL::GDAL PROJ::proj)

# --- post-processor ----------------------------------------------------------------------------
file(GLOB FRANA_POST_SOURCES CONFIGURE_DEPENDS postprocess/*.cpp)
add_library(frana_post ${FRANA_POST_SOURCES})
target_include_directories(frana_post PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frana_post PUBLIC frana_core frana_io
                      PRIVATE frana_gis GDAL::GDAL nlohmann_json::nlohmann_json ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS frana_post MODULES ${VTK_LIBRARIES})

# --- executable --------------------------------------------------------------------------------
file(GLOB FRANA_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(frana ${FRANA_APP_SOURCES})
target_link_libraries(frana PRIVATE frana_core frana_model frana_mesh frana_io frana_sim frana_gis
                      frana_post CLI11::CLI11 nlohmann_json::nlohmann_json)

if(FRANA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FRANA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

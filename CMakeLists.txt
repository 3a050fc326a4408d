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

# --- the solver library ------------------------------------------------------------------------
file(GLOB FRANA_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/model/*.cpp src/mesh/*.cpp src/fem/*.cpp src/solve/*.cpp src/sim/*.cpp
     src/io/*.cpp)
add_library(frana_lib ${FRANA_SOURCES})
set_target_properties(frana_lib PROPERTIES OUTPUT_NAME frana)
add_library(frana::frana ALIAS frana_lib)
target_include_directories(frana_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                                            ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(frana_lib
  PUBLIC Eigen3::Eigen fmt::fmt TBB::tbb TBB::tbbmalloc frana_warnings
  PRIVATE CGAL::CGAL CGAL::TBB_support tomlplusplus::tomlplusplus
          nlohmann_json::nlohmann_json frana_hdf5 frana_suitesparse frana_hypre
          OpenMP::OpenMP_CXX ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS frana_lib MODULES ${VTK_LIBRARIES})

# --- GIS pre-processor -------------------------------------------------------------------------
file(GLOB FRANA_GIS_SOURCES CONFIGURE_DEPENDS gis/*.cpp)
add_library(frana_gis ${FRANA_GIS_SOURCES})
target_include_directories(frana_gis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frana_gis PUBLIC frana_lib PRIVATE GDAL::GDAL PROJ::proj)

# --- post-processor ----------------------------------------------------------------------------
file(GLOB FRANA_POST_SOURCES CONFIGURE_DEPENDS postprocess/*.cpp)
add_library(frana_post ${FRANA_POST_SOURCES})
target_include_directories(frana_post PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frana_post PUBLIC frana_lib PRIVATE frana_gis GDAL::GDAL nlohmann_json::nlohmann_json
                      ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS frana_post MODULES ${VTK_LIBRARIES})

# --- executable --------------------------------------------------------------------------------
file(GLOB FRANA_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(frana ${FRANA_APP_SOURCES})
target_link_libraries(frana PRIVATE frana_lib frana_gis frana_post CLI11::CLI11
                      nlohmann_json::nlohmann_json)

if(FRANA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FRANA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

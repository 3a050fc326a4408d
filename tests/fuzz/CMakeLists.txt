# libFuzzer harnesses of Frana's input readers: a project of its own, built with clang into a
# build folder of its own by tests/fuzz/run.sh (the main build uses GCC, which has no
# libFuzzer). Each harness is built with AddressSanitizer and UndefinedBehaviorSanitizer; the
# readers' own sources are compiled in, so the fuzzer sees their coverage.
#
# Harnesses (one frana_fuzz_harness() each, one corpus folder each under corpus/):
#   fuzz_case_toml   io::parse_case, the case file reader (src/io/case_toml*.cpp)
#   fuzz_gis_raster  gis::inspect_raster and gis::resample, the raster reader (gis/raster.cpp)
#   fuzz_gis_vector  gis::read_paths, centre_lonlat, polygon_envelope and rasterize, the vector
#                    reader (gis/vector.cpp)
# The GIS harnesses link the system's GDAL, which is not instrumented: the fuzzer sees the
# coverage of gis/ only, and ASan sees in GDAL only what its interceptors see (memcpy, frees).
cmake_minimum_required(VERSION 3.25)
project(frana_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14 (tests/fuzz/run.sh does)")
endif()

get_filename_component(FRANA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(GDAL REQUIRED)

set(FRANA_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                     -fno-omit-frame-pointer -g -O1)

# The case reader with what it depends on, instrumented for coverage. Mesh walls are read by
# io/surface_mesh.cpp through VTK; the harness replaces it with stub_surface_mesh.cpp (a case
# naming a mesh file gets an InputError), so the fuzzer explores the TOML, not VTK.
# Only the sources the reader calls into (nm of the case_toml*.cpp.o), to keep the build short.
file(GLOB FRANA_FUZZ_CASE_SOURCES CONFIGURE_DEPENDS ${FRANA_ROOT}/src/io/case_toml*.cpp)
add_library(frana_fuzz_case STATIC
            ${FRANA_FUZZ_CASE_SOURCES} ${FRANA_ROOT}/src/core/error.cpp
            ${FRANA_ROOT}/src/model/Material.cpp ${FRANA_ROOT}/src/model/ProbeSpec.cpp
            stub_surface_mesh.cpp)
target_include_directories(frana_fuzz_case PUBLIC ${FRANA_ROOT}/src)
target_compile_options(frana_fuzz_case PUBLIC ${FRANA_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(frana_fuzz_case PUBLIC -fsanitize=address,undefined)
# The TOML parser header-only, so that it is instrumented too.
target_compile_definitions(frana_fuzz_case PUBLIC TOML_HEADER_ONLY=1)
target_link_libraries(frana_fuzz_case PUBLIC Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus)

# The GIS readers with what they depend on (the readers and their GDAL helpers), instrumented.
add_library(frana_fuzz_gis STATIC
            ${FRANA_ROOT}/gis/raster.cpp ${FRANA_ROOT}/gis/vector.cpp
            ${FRANA_ROOT}/gis/gdal_support.cpp ${FRANA_ROOT}/src/core/error.cpp)
target_include_directories(frana_fuzz_gis PUBLIC ${FRANA_ROOT} ${FRANA_ROOT}/src)
target_compile_options(frana_fuzz_gis PUBLIC ${FRANA_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(frana_fuzz_gis PUBLIC -fsanitize=address,undefined)
target_link_libraries(frana_fuzz_gis PUBLIC Eigen3::Eigen GDAL::GDAL fmt::fmt)

function(frana_fuzz_harness name library)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${library})
endfunction()

frana_fuzz_harness(fuzz_case_toml frana_fuzz_case)
frana_fuzz_harness(fuzz_gis_raster frana_fuzz_gis)
frana_fuzz_harness(fuzz_gis_vector frana_fuzz_gis)

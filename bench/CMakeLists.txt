# Benchmarks print timings; nothing here is asserted (docs/design.md section 9).
add_executable(frana_bench_mesh bench_mesh.cpp)
target_link_libraries(frana_bench_mesh PRIVATE frana_lib benchmark::benchmark)

# Linear solver backends on the pressure and momentum systems of a 100k-node step; controls the
# OpenMP (Eigen) and OpenBLAS (CHOLMOD) threads besides TBB's.
add_executable(frana_bench_solvers bench_solvers.cpp)
target_link_libraries(frana_bench_solvers PRIVATE frana_lib OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})

# Whole steps of a 3D dam break with ~100k nodes: us per node-step and its breakdown.
add_executable(frana_bench_step bench_step.cpp)
target_link_libraries(frana_bench_step PRIVATE frana_lib OpenMP::OpenMP_CXX)

# `frana prepare` on a 4 km x 3 km DEM at h = 10 m with a 30e6 m3 release and a lake: seconds
# per phase of the GIS pipeline (issue target: under 10 s on 2 cores).
add_executable(frana_bench_prepare bench_prepare.cpp)
target_link_libraries(frana_bench_prepare PRIVATE frana_lib frana_gis)

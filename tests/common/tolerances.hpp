#pragma once
// Every tolerance the tests use, with the reason for its size. A test asserts a physical number
// against one of these; none is loosened to make a test pass.
#include <limits>

namespace frana::test {

/// Sums of O(10^4-10^5) tet volumes of O(1) relative size: round-off grows like sqrt(n) eps,
/// bounded well below 1e-12 for the meshes of the unit tests.
inline constexpr double volume_roundoff = 1e-12;
/// Re-tessellating the same points must give the same mesh; the sum order of kept volumes may
/// differ between runs of the parallel Delaunay, so allow summation round-off only.
inline constexpr double retessellation_drift = 1e-9;
/// A sphere of radius R sampled with a surface layer at spacing h = R/10: the inscribed
/// polyhedron misses O((h/R)^2) of the volume (about 1-2% here); 3% bounds it with margin.
inline constexpr double sphere_volume = 0.03;
/// Share of the outermost layer that must be detected as free surface (issue acceptance).
inline constexpr double free_surface_share = 0.99;
/// Add/remove keeps the node count close to the target density.
inline constexpr double add_remove_count = 0.02;
/// Add/remove must not change the kept-mesh volume by more than this fraction.
inline constexpr double add_remove_volume = 0.01;
/// Geometric predicates on unit-size inputs: a few ulps.
inline constexpr double geometry_eps = 1e-12;

/// GIS bodies filled with columns of round(t / h) particles of h^3: each column is off by at
/// most h/2 of its thickness, unbiased on average; over the ~10^3 columns of a test body the sum
/// stays within 2% (the acceptance bound of the GIS issue), rim columns thinner than h/2 included.
inline constexpr double gis_volume = 0.02;
/// The same terrain prepared from a raster in EPSG:4326 and one in UTM: node positions agree
/// within h/10 (issue acceptance); the bilinear resampling of the two rasters differs by
/// O(pixel^2 |z''|), far below it.
inline constexpr double gis_crs_agreement = 0.1; // in units of h
/// Two ways of giving the same body (rupture = DEM - thickness on the same pixels): bilinear
/// resampling is linear, so nodes differ by round-off of elevations ~10^3 m only.
inline constexpr double gis_same_nodes = 1e-9; // m

} // namespace frana::test

// Outlines of the bodies as GeoJSON (prepare.hpp: outlines_geojson).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include <cpl_vsi.h>
#include <fmt/format.h>
#include <gdal_alg.h>
#include <ogrsf_frmts.h>

#include "gis/gdal_support.hpp"
#include "gis/prepare.hpp"

namespace frana::gis {

std::string outlines_geojson(const PreparedCase& prepared, const model::CaseSpec& spec,
                             bool releases) {
    const detail::QuietGdal quiet;
    const NodeGrid& grid = prepared.grid;
    const std::vector<index_t>& body =
        releases ? prepared.release_of_node : prepared.reservoir_of_node;
    // A raster of body index + 1 (0 = none) on the node grid, north row first.
    GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
    detail::Dataset raster(mem->Create("", grid.nx, grid.ny, 1, GDT_Int32, nullptr));
    double geo[6] = {grid.x0 - 0.5 * grid.h, grid.h, 0, grid.y_max() + 0.5 * grid.h, 0, -grid.h};
    raster->SetGeoTransform(geo);
    raster->SetProjection(grid.crs_wkt.c_str());
    std::vector<std::int32_t> rows(grid.size());
    for (index_t j = 0; j < grid.ny; ++j)
        for (index_t i = 0; i < grid.nx; ++i)
            rows[grid.at(i, grid.ny - 1 - j)] = body[grid.at(i, j)] + 1;
    GDALRasterBand* band = raster->GetRasterBand(1);
    if (band->RasterIO(GF_Write, 0, 0, grid.nx, grid.ny, rows.data(), grid.nx, grid.ny, GDT_Int32,
                       0, 0, nullptr) != CE_None)
        throw std::runtime_error("outlines: cannot fill the raster: " + detail::gdal_reason());

    // Polygonize into memory (only the pixels of a body: the band is its own mask), then copy
    // with the attributes into a GeoJSON file in GDAL's virtual memory file system.
    GDALDriver* memory = GetGDALDriverManager()->GetDriverByName("Memory");
    detail::Dataset polygons(memory->Create("", 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference srs = detail::srs_from(grid.crs_wkt);
    OGRLayer* cells = polygons->CreateLayer("cells", &srs, wkbPolygon, nullptr);
    OGRFieldDefn id("id", OFTInteger);
    cells->CreateField(&id);
    if (GDALPolygonize(band, band, OGRLayer::ToHandle(cells), 0, nullptr, nullptr, nullptr) !=
        CE_None)
        throw std::runtime_error("outlines: cannot polygonize: " + detail::gdal_reason());

    static int counter = 0;
    const std::string path = fmt::format("/vsimem/frana_outlines_{}.geojson", ++counter);
    GDALDriver* geojson = GetGDALDriverManager()->GetDriverByName("GeoJSON");
    std::string text;
    {
        detail::Dataset out(geojson->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
        if (!out) throw std::runtime_error("outlines: " + detail::gdal_reason());
        OGRLayer* layer =
            out->CreateLayer(releases ? "releases" : "reservoirs", &srs, wkbPolygon, nullptr);
        for (const char* name : {"name", "material", "kind"}) {
            OGRFieldDefn f(name, OFTString);
            layer->CreateField(&f);
        }
        cells->ResetReading();
        for (auto& cell : *cells) {
            const auto k = static_cast<std::size_t>(cell->GetFieldAsInteger(0) - 1);
            const auto& [name, material] =
                releases
                    ? std::pair{spec.gis->releases[k].name, spec.gis->releases[k].material}
                    : std::pair{spec.gis->reservoirs[k].name, spec.gis->reservoirs[k].material};
            OGRFeature feature(layer->GetLayerDefn());
            feature.SetGeometry(cell->GetGeometryRef());
            feature.SetField("name", name.c_str());
            feature.SetField("material", spec.materials[material].name.c_str());
            feature.SetField("kind", releases ? "release" : "reservoir");
            if (layer->CreateFeature(&feature) != OGRERR_NONE)
                throw std::runtime_error("outlines: " + detail::gdal_reason());
        }
    }
    vsi_l_offset size = 0;
    GByte* bytes = VSIGetMemFileBuffer(path.c_str(), &size, TRUE);
    if (bytes != nullptr) text.assign(reinterpret_cast<const char*>(bytes), size);
    VSIFree(bytes);
    return text;
}

} // namespace frana::gis

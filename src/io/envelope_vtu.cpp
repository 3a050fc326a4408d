#include "io/envelope_vtu.hpp"

#include <algorithm>
#include <limits>
#include <span>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_messages.hpp"
#include "io/vtu_reader.hpp"

namespace frana::io {

namespace fs = std::filesystem;
using detail::error_code_text;
using detail::VtkMessages;

namespace {

template <typename Array>
vtkSmartPointer<Array> new_array(const std::string& name, int components, vtkIdType tuples) {
    auto array = vtkSmartPointer<Array>::New();
    array->SetName(name.c_str());
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(tuples);
    return array;
}

vtkSmartPointer<vtkDoubleArray> vectors(const std::string& name, std::span<const Vec3> values) {
    auto array = new_array<vtkDoubleArray>(name, 3, static_cast<vtkIdType>(values.size()));
    double* out = array->GetPointer(0);
    for (std::size_t i = 0; i < values.size(); ++i)
        for (int k = 0; k < 3; ++k) out[3 * i + static_cast<std::size_t>(k)] = values[i][k];
    return array;
}

vtkSmartPointer<vtkDoubleArray> scalars(const std::string& name, std::span<const real> values) {
    auto array = new_array<vtkDoubleArray>(name, 1, static_cast<vtkIdType>(values.size()));
    std::copy(values.begin(), values.end(), array->GetPointer(0));
    return array;
}

/// Column m of an n x k row-major array.
vtkSmartPointer<vtkDoubleArray> column(const std::string& name, const std::vector<real>& values,
                                       std::size_t n, std::size_t k, std::size_t m) {
    auto array = new_array<vtkDoubleArray>(name, 1, static_cast<vtkIdType>(n));
    double* out = array->GetPointer(0);
    for (std::size_t b = 0; b < n; ++b) out[b] = values[b * k + m];
    return array;
}

vtkSmartPointer<vtkDoubleArray> one_value(const char* name, double value) {
    auto array = new_array<vtkDoubleArray>(name, 1, 1);
    array->SetValue(0, value);
    return array;
}

void check_sizes(const fs::path& file, const EnvelopeData& d) {
    const std::size_t n = d.position.size(), k = d.materials.size();
    const auto check = [&](const char* name, std::size_t size, std::size_t expected) {
        if (size != expected)
            throw std::invalid_argument(fmt::format(
                "{}: envelope array {} has {} values for {} nodes and {} materials (expected {})",
                file.string(), name, size, n, k, expected));
    };
    check("water", d.water.size(), k);
    check("normal", d.normal.size(), n);
    check("area", d.area.size(), n);
    check("surface", d.surface.size(), n);
    check("initial_water_elevation", d.initial_water_elevation.size(), n);
    check("max_surface_elevation", d.max_surface_elevation.size(), n);
    check("max_speed", d.max_speed.size(), n);
    check("wetted", d.wetted.size(), n);
    check("max_flow_height", d.max_flow_height.size(), n * k);
    check("flow_height", d.flow_height.size(), n * k);
    check("arrival_time", d.arrival_time.size(), n * k);
    if (d.grid) check("grid ij", d.grid->ij.size(), n);
}

vtkSmartPointer<vtkUnstructuredGrid> make_grid(const EnvelopeData& d) {
    const std::size_t n = d.position.size(), k = d.materials.size();
    const auto tuples = static_cast<vtkIdType>(n);
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkPoints> points;
    points->SetData(vectors("Points", d.position));
    grid->SetPoints(points);

    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfTuples(tuples + 1);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfTuples(tuples);
    for (vtkIdType i = 0; i < tuples; ++i) {
        offsets->SetValue(i, i);
        connectivity->SetValue(i, i);
    }
    offsets->SetValue(tuples, tuples);
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    grid->SetCells(VTK_VERTEX, cells);

    vtkPointData* pd = grid->GetPointData();
    pd->AddArray(vectors("normal", d.normal));
    pd->AddArray(scalars("area", d.area));
    auto surface = new_array<vtkIntArray>("surface", 1, tuples);
    std::copy(d.surface.begin(), d.surface.end(), surface->GetPointer(0));
    pd->AddArray(surface);
    pd->AddArray(scalars("initial_water_elevation", d.initial_water_elevation));
    pd->AddArray(scalars("max_surface_elevation", d.max_surface_elevation));
    pd->AddArray(scalars("max_speed", d.max_speed));
    auto wetted = new_array<vtkUnsignedCharArray>("wetted", 1, tuples);
    std::copy(d.wetted.begin(), d.wetted.end(), wetted->GetPointer(0));
    pd->AddArray(wetted);
    for (std::size_t m = 0; m < k; ++m) {
        const std::string& name = d.materials[m];
        pd->AddArray(column("max_flow_height." + name, d.max_flow_height, n, k, m));
        pd->AddArray(column("flow_height." + name, d.flow_height, n, k, m));
        pd->AddArray(column("arrival_time." + name, d.arrival_time, n, k, m));
    }
    if (d.grid) {
        auto ij = new_array<vtkIntArray>("grid_ij", 2, tuples);
        for (std::size_t b = 0; b < n; ++b)
            for (int c = 0; c < 2; ++c)
                ij->SetComponent(static_cast<vtkIdType>(b), c,
                                 static_cast<double>(d.grid->ij[b][static_cast<std::size_t>(c)]));
        pd->AddArray(ij);
    }

    vtkFieldData* fd = grid->GetFieldData();
    fd->AddArray(one_value("time", d.time));
    fd->AddArray(one_value("spacing", d.spacing));
    fd->AddArray(one_value("still_water_level", d.still_water_level));
    fd->AddArray(one_value("arrival_threshold", d.arrival_threshold));
    auto origin = new_array<vtkDoubleArray>("origin", 3, 1);
    for (int c = 0; c < 3; ++c) origin->SetComponent(0, c, d.origin[static_cast<std::size_t>(c)]);
    fd->AddArray(origin);
    for (const auto& [name, value] :
         {std::pair<const char*, const std::string*>{"crs_wkt", &d.crs_wkt},
          std::pair<const char*, const std::string*>{"case_name", &d.case_name}}) {
        vtkNew<vtkStringArray> text;
        text->SetName(name);
        text->InsertNextValue(value->c_str());
        fd->AddArray(text);
    }
    return grid;
}

using detail::arrays_of;
using detail::values_of;

} // namespace

void write_envelope_vtu(const fs::path& file, const EnvelopeData& data) {
    check_sizes(file, data);
    const vtkSmartPointer<vtkUnstructuredGrid> grid = make_grid(data);
    write_atomically(file, [&](const fs::path& tmp) {
        VtkMessages messages;
        vtkNew<vtkXMLUnstructuredGridWriter> writer;
        messages.watch(writer);
        messages.watch(writer->GetExecutive());
        writer->SetInputData(grid);
        writer->SetFileName(tmp.c_str());
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff();
        writer->SetCompressorTypeToZLib();
        writer->SetHeaderTypeToUInt64();
        const int ok = writer->Write();
        const unsigned long code = writer->GetErrorCode();
        if (ok != 1 || code != vtkErrorCode::NoError || messages.has_error()) {
            const std::string reason = messages.has_error() ? messages.error()
                                       : code != vtkErrorCode::NoError
                                           ? error_code_text(code)
                                           : std::string("VTK writer failed");
            throw InputError(fmt::format("{}: cannot write ({})", file.string(), reason));
        }
    });
}

EnvelopeVtuContents read_envelope_vtu(const fs::path& file) {
    const vtkSmartPointer<vtkUnstructuredGrid> grid = detail::read_unstructured_grid(file);
    EnvelopeVtuContents out;
    const vtkIdType points = grid->GetNumberOfPoints();
    if (points > 0) {
        const std::vector<real> flat = values_of(grid->GetPoints()->GetData());
        for (std::size_t i = 0; i + 2 < flat.size(); i += 3)
            out.points.emplace_back(flat[i], flat[i + 1], flat[i + 2]);
    }
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
        if (grid->GetCellType(c) == VTK_VERTEX) ++out.vertices;
    out.point_arrays = arrays_of(grid->GetPointData());
    out.field_arrays = arrays_of(grid->GetFieldData());
    if (auto* crs = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray("crs_wkt"));
        crs != nullptr && crs->GetNumberOfValues() > 0)
        out.crs_wkt = crs->GetValue(0);
    return out;
}

} // namespace frana::io

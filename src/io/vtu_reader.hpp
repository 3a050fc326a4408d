#pragma once
// Reading an XML unstructured grid (.vtu) back, shared by the readers of src/io (the step files
// of vtk_output, the envelope of envelope_vtu). Internal to src/io: it includes VTK headers.
#include <filesystem>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "core/error.hpp"
#include "core/types.hpp"
#include "io/vtk_messages.hpp"

namespace frana::io::detail {

/// The grid of a .vtu file. Throws InputError "FILE: cannot read ..." for a missing file, a file
/// VTK cannot parse, or corrupt data.
inline vtkSmartPointer<vtkUnstructuredGrid>
read_unstructured_grid(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw InputError(fmt::format("{}: cannot read (no such file)", file.string()));
    VtkMessages messages;
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    messages.watch(reader);
    messages.watch(reader->GetExecutive());
    reader->SetReaderErrorObserver(messages.callback());
    reader->SetParserErrorObserver(messages.callback());
    reader->SetFileName(file.c_str());
    try {
        reader->Update();
    } catch (const std::exception& e) {
        // Corrupt block headers can make VTK size a buffer from garbage (std::length_error).
        throw InputError(
            fmt::format("{}: cannot read as a VTK unstructured grid (corrupt data: {})",
                        file.string(), e.what()));
    }
    vtkUnstructuredGrid* grid = reader->GetOutput();
    if (messages.has_error() || reader->GetErrorCode() != vtkErrorCode::NoError || grid == nullptr)
        throw InputError(fmt::format(
            "{}: cannot read as a VTK unstructured grid ({})", file.string(),
            messages.has_error() ? messages.error() : error_code_text(reader->GetErrorCode())));
    return grid;
}

/// The values of an array, tuple by tuple.
inline std::vector<real> values_of(vtkDataArray* array) {
    const vtkIdType tuples = array->GetNumberOfTuples();
    const int components = array->GetNumberOfComponents();
    std::vector<real> values(static_cast<std::size_t>(tuples * components));
    std::size_t i = 0;
    for (vtkIdType t = 0; t < tuples; ++t)
        for (int c = 0; c < components; ++c) values[i++] = array->GetComponent(t, c);
    return values;
}

/// Every named numeric array of point, cell or field data, by name.
inline std::map<std::string, std::vector<real>> arrays_of(vtkFieldData* data) {
    std::map<std::string, std::vector<real>> arrays;
    for (int a = 0; a < data->GetNumberOfArrays(); ++a) {
        vtkDataArray* array = data->GetArray(a);
        if (array != nullptr && array->GetName() != nullptr)
            arrays.emplace(array->GetName(), values_of(array));
    }
    return arrays;
}

} // namespace frana::io::detail

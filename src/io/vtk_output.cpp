#include "io/vtk_output.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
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
#include "core/log.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_messages.hpp"
#include "io/vtu_reader.hpp"

namespace frana::io {

namespace fs = std::filesystem;
using model::NodeFlag;

static_assert(invalid_index == -1, "the .vtu marks nodes without material with -1");
static_assert(sizeof(index_t) == sizeof(int), "material arrays are written as vtkIntArray");

using detail::error_code_text;
using detail::VtkMessages;

namespace {

// --- building the grid -------------------------------------------------------------------------

template <typename Array>
vtkSmartPointer<Array> new_array(const char* name, int components, vtkIdType tuples) {
    auto array = vtkSmartPointer<Array>::New();
    array->SetName(name);
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(tuples);
    return array;
}

vtkSmartPointer<vtkDoubleArray> vector_array(const char* name, std::span<const Vec3> values) {
    auto array = new_array<vtkDoubleArray>(name, 3, static_cast<vtkIdType>(values.size()));
    double* out = array->GetPointer(0);
    for (std::size_t i = 0; i < values.size(); ++i)
        for (int k = 0; k < 3; ++k) out[3 * i + static_cast<std::size_t>(k)] = values[i][k];
    return array;
}

vtkSmartPointer<vtkDoubleArray> scalar_array(const char* name, std::span<const real> values) {
    auto array = new_array<vtkDoubleArray>(name, 1, static_cast<vtkIdType>(values.size()));
    std::copy(values.begin(), values.end(), array->GetPointer(0));
    return array;
}

vtkSmartPointer<vtkIntArray> index_array(const char* name, std::span<const index_t> values) {
    auto array = new_array<vtkIntArray>(name, 1, static_cast<vtkIdType>(values.size()));
    std::copy(values.begin(), values.end(), array->GetPointer(0));
    return array;
}

/// The raw flags, and one 0/1 array per flag so that ParaView can threshold on it.
void add_flag_arrays(vtkPointData* data, std::span<const model::Flags> flags) {
    struct Named {
        const char* name;
        NodeFlag bit;
    };
    constexpr std::array<Named, 5> named{{{"free_surface", NodeFlag::free_surface},
                                          {"wall", NodeFlag::wall},
                                          {"basal", NodeFlag::basal},
                                          {"isolated", NodeFlag::isolated},
                                          {"active", NodeFlag::active}}};
    const auto n = static_cast<vtkIdType>(flags.size());
    auto raw = new_array<vtkUnsignedCharArray>("flags", 1, n);
    std::copy(flags.begin(), flags.end(), raw->GetPointer(0));
    data->AddArray(raw);
    for (const Named& flag : named) {
        auto array = new_array<vtkUnsignedCharArray>(flag.name, 1, n);
        unsigned char* out = array->GetPointer(0);
        for (std::size_t i = 0; i < flags.size(); ++i) out[i] = model::has(flags[i], flag.bit);
        data->AddArray(array);
    }
}

/// The most frequent material among the moving nodes of `tet` (smallest id on a tie), or -1.
index_t majority_material(const Tet& tet, std::span<const index_t> material,
                          std::span<const model::Flags> flags) {
    std::array<index_t, 4> found{};
    std::size_t n = 0;
    for (const index_t v : tet)
        if (!model::is_fixed(flags[v]) && material[v] != invalid_index) found[n++] = material[v];
    index_t best = invalid_index;
    std::size_t best_count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t count = 0;
        for (std::size_t j = 0; j < n; ++j) count += found[j] == found[i] ? 1U : 0U;
        if (count > best_count || (count == best_count && found[i] < best)) {
            best = found[i];
            best_count = count;
        }
    }
    return best;
}

/// Cells of the grid: the kept tets, with their volume and majority material as cell data.
void add_kept_tets(vtkUnstructuredGrid* grid, const model::ParticleCloud& cloud,
                   const mesh::TetMesh& mesh) {
    const index_t nodes = cloud.size();
    const auto cells = static_cast<vtkIdType>(mesh.kept.size());
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfTuples(cells + 1);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfTuples(4 * cells);
    auto volume = new_array<vtkDoubleArray>("volume", 1, cells);
    auto material = new_array<vtkIntArray>("material", 1, cells);

    vtkIdType* offset = offsets->GetPointer(0);
    vtkIdType* connect = connectivity->GetPointer(0);
    double* vol = volume->GetPointer(0);
    int* mat = material->GetPointer(0);
    const std::span<const Vec3> x = cloud.position();
    for (vtkIdType c = 0; c < cells; ++c) {
        const Tet& tet =
            mesh.tets[static_cast<std::size_t>(mesh.kept[static_cast<std::size_t>(c)])];
        for (std::size_t k = 0; k < 4; ++k) {
            if (tet[k] < 0 || tet[k] >= nodes)
                throw std::invalid_argument(
                    fmt::format("write_vtu: kept tet {} references node {} of a cloud of {} nodes",
                                mesh.kept[static_cast<std::size_t>(c)], tet[k], nodes));
            connect[4 * c + static_cast<vtkIdType>(k)] = tet[k];
        }
        offset[c] = 4 * c;
        const Vec3 &a = x[tet[0]], &b = x[tet[1]], &cc = x[tet[2]], &d = x[tet[3]];
        vol[c] = (b - a).dot((cc - a).cross(d - a)) / 6.0;
        mat[c] = majority_material(tet, cloud.material(), cloud.flags());
    }
    offset[cells] = 4 * cells;

    vtkNew<vtkCellArray> tets;
    tets->SetData(offsets, connectivity);
    grid->SetCells(VTK_TETRA, tets);
    grid->GetCellData()->AddArray(volume);
    grid->GetCellData()->AddArray(material);
}

vtkSmartPointer<vtkUnstructuredGrid> make_grid(const model::ParticleCloud& cloud,
                                               const mesh::TetMesh& mesh, double time) {
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkPoints> points;
    points->SetData(vector_array("Points", cloud.position()));
    grid->SetPoints(points);
    add_kept_tets(grid, cloud, mesh);

    vtkPointData* data = grid->GetPointData();
    data->AddArray(vector_array("velocity", cloud.velocity()));
    data->AddArray(scalar_array("pressure", cloud.pressure()));
    data->AddArray(index_array("material", cloud.material()));
    add_flag_arrays(data, cloud.flags());
    data->AddArray(scalar_array("volume", cloud.volume()));
    data->AddArray(vector_array("normal", cloud.normal()));

    auto time_array = new_array<vtkDoubleArray>("time", 1, 1);
    time_array->SetValue(0, time);
    grid->GetFieldData()->AddArray(time_array);
    return grid;
}

// --- .pvd --------------------------------------------------------------------------------------

/// The five predefined XML entities.
constexpr std::array<std::pair<char, std::string_view>, 5> xml_entities{
    {{'&', "&amp;"}, {'<', "&lt;"}, {'>', "&gt;"}, {'"', "&quot;"}, {'\'', "&apos;"}}};

std::string xml_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        const auto* e = std::find_if(xml_entities.begin(), xml_entities.end(),
                                     [c](const auto& entity) { return entity.first == c; });
        if (e != xml_entities.end())
            out += e->second;
        else
            out += c;
    }
    return out;
}

std::string xml_unescape(std::string_view text) {
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
        const auto* e =
            std::find_if(xml_entities.begin(), xml_entities.end(), [&](const auto& entity) {
                return text.substr(i, entity.second.size()) == entity.second;
            });
        if (e != xml_entities.end()) {
            out += e->first;
            i += e->second.size();
        } else {
            out += text[i++];
        }
    }
    return out;
}

std::string pvd_text(const std::vector<PvdEntry>& entries) {
    std::string text = "<?xml version=\"1.0\"?>\n"
                       "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                       "  <Collection>\n";
    for (const PvdEntry& e : entries)
        text += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                            e.time, xml_escape(e.file.generic_string()));
    text += "  </Collection>\n</VTKFile>\n";
    return text;
}

/// `file` relative to `folder`, both taken relative to the working directory.
fs::path relative_to(const fs::path& file, const fs::path& folder) {
    std::error_code ec;
    fs::path relative = fs::relative(file, folder.empty() ? fs::path(".") : folder, ec);
    if (ec || relative.empty()) return fs::absolute(file);
    return relative;
}

/// The value of attribute `name` in the XML element text `element`, if present.
std::optional<std::string_view> attribute(std::string_view element, std::string_view name) {
    const std::string key = fmt::format(" {}=\"", name);
    const auto at = element.find(key);
    if (at == std::string_view::npos) return std::nullopt;
    const auto begin = at + key.size();
    const auto end = element.find('"', begin);
    if (end == std::string_view::npos) return std::nullopt;
    return element.substr(begin, end - begin);
}

std::string read_whole_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot read (cannot open the file)", file.string()));
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// --- reading a .vtu ----------------------------------------------------------------------------

using detail::arrays_of;
using detail::values_of;

/// Checks that the array `name` exists with `components` components and `tuples` tuples.
const std::vector<real>& required(const std::map<std::string, std::vector<real>>& arrays,
                                  vtkDataSetAttributes* data, const char* name, int components,
                                  vtkIdType tuples, const fs::path& file, const char* kind) {
    vtkDataArray* array = data->GetArray(name);
    if (array == nullptr || array->GetNumberOfComponents() != components ||
        array->GetNumberOfTuples() != tuples)
        throw InputError(fmt::format("{}: {} array '{}': missing or not {} component(s) x {}",
                                     file.string(), kind, name, components, tuples));
    return arrays.at(name);
}

std::vector<Vec3> as_vectors(const std::vector<real>& flat) {
    std::vector<Vec3> v(flat.size() / 3);
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    return v;
}

template <typename T>
std::vector<T> as(const std::vector<real>& flat) {
    std::vector<T> v(flat.size());
    std::transform(flat.begin(), flat.end(), v.begin(), [](real x) { return static_cast<T>(x); });
    return v;
}

std::vector<Tet> tets_of(vtkUnstructuredGrid* grid, const fs::path& file) {
    const vtkIdType points = grid->GetNumberOfPoints();
    const vtkIdType cells = grid->GetNumberOfCells();
    std::vector<Tet> tets(static_cast<std::size_t>(cells));
    for (vtkIdType c = 0; c < cells; ++c) {
        vtkIdType n = 0;
        const vtkIdType* ids = nullptr;
        if (grid->GetCellType(c) != VTK_TETRA)
            throw InputError(fmt::format("{}: cell {} is not a tetrahedron (VTK cell type {})",
                                         file.string(), c, grid->GetCellType(c)));
        grid->GetCellPoints(c, n, ids);
        if (n != 4)
            throw InputError(fmt::format("{}: tetrahedron {} has {} points", file.string(), c, n));
        for (vtkIdType k = 0; k < n; ++k) {
            if (ids[k] < 0 || ids[k] >= points)
                throw InputError(fmt::format("{}: cell {} references point {} of {}", file.string(),
                                             c, ids[k], points));
            tets[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] =
                static_cast<index_t>(ids[k]);
        }
    }
    return tets;
}

/// Writes a grid made by make_grid atomically.
void write_grid(const fs::path& file, const vtkSmartPointer<vtkUnstructuredGrid>& grid,
                const mesh::TetMesh& mesh) {
    // 32-bit ids halve the connectivity on disk; offsets reach 4 x (kept tets).
    const bool ids_fit_32_bits =
        4 * static_cast<std::int64_t>(mesh.kept.size()) <= std::numeric_limits<std::int32_t>::max();

    write_atomically(file, [&](const fs::path& tmp) {
        VtkMessages messages;
        vtkNew<vtkXMLUnstructuredGridWriter> writer;
        messages.watch(writer);
        messages.watch(writer->GetExecutive()); // a failed write is also reported by the pipeline
        writer->SetInputData(grid);
        writer->SetFileName(tmp.c_str());
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff(); // raw binary, not base64
        writer->SetCompressorTypeToZLib();
        writer->SetHeaderTypeToUInt64(); // blocks over 4 GB stay addressable
        if (ids_fit_32_bits) writer->SetIdTypeToInt32();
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

} // namespace

// --- public API --------------------------------------------------------------------------------

void write_vtu(const fs::path& file, const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
               double time) {
    write_grid(file, make_grid(cloud, mesh, time), mesh);
}

void write_vtu(const fs::path& file, const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
               double time, const Georeference& georeference) {
    const vtkSmartPointer<vtkUnstructuredGrid> grid = make_grid(cloud, mesh, time);
    auto origin = new_array<vtkDoubleArray>("origin", 3, 1);
    for (int k = 0; k < 3; ++k)
        origin->SetComponent(0, k, georeference.origin[static_cast<std::size_t>(k)]);
    grid->GetFieldData()->AddArray(origin);
    vtkNew<vtkStringArray> crs;
    crs->SetName("crs_wkt");
    crs->InsertNextValue(georeference.crs_wkt.c_str());
    grid->GetFieldData()->AddArray(crs);
    write_grid(file, grid, mesh);
}

PvdSeries::PvdSeries(fs::path pvd_file, std::vector<PvdEntry> entries)
    : pvd_file_(std::move(pvd_file)), entries_(std::move(entries)) {}

void PvdSeries::add(double time, const fs::path& vtu_file) {
    if (!std::isfinite(time))
        throw std::invalid_argument(
            fmt::format("{}: step time {} is not finite", pvd_file_.string(), time));
    std::vector<PvdEntry> entries = entries_;
    std::erase_if(entries, [time](const PvdEntry& e) { return e.time >= time; });
    entries.push_back({time, relative_to(vtu_file, pvd_file_.parent_path())});
    write_text_atomically(pvd_file_, pvd_text(entries));
    entries_ = std::move(entries);
}

std::vector<PvdEntry> read_pvd(const fs::path& pvd_file) {
    const std::string text = read_whole_file(pvd_file);
    if (text.find("type=\"Collection\"") == std::string::npos)
        throw InputError(fmt::format("{}: not a ParaView .pvd collection", pvd_file.string()));
    std::vector<PvdEntry> entries;
    for (std::size_t at = text.find("<DataSet"); at != std::string::npos;
         at = text.find("<DataSet", at + 1)) {
        const std::size_t end = text.find('>', at);
        const std::string_view element =
            std::string_view(text).substr(at, end == std::string::npos ? end : end - at);
        const auto timestep = attribute(element, "timestep");
        const auto file = attribute(element, "file");
        PvdEntry entry;
        bool valid = timestep && file && !file->empty();
        if (valid) {
            const char* last = timestep->data() + timestep->size();
            const auto [ptr, error] = std::from_chars(timestep->data(), last, entry.time);
            valid = error == std::errc{} && ptr == last;
        }
        if (!valid)
            throw InputError(fmt::format("{}: DataSet {}: needs a numeric timestep and a file",
                                         pvd_file.string(), entries.size()));
        entry.file = xml_unescape(*file);
        entries.push_back(std::move(entry));
    }
    return entries;
}

VtuContents read_vtu(const fs::path& file) {
    const vtkSmartPointer<vtkUnstructuredGrid> grid = detail::read_unstructured_grid(file);

    VtuContents out;
    const vtkIdType points = grid->GetNumberOfPoints();
    const vtkIdType cells = grid->GetNumberOfCells();
    if (points > std::numeric_limits<index_t>::max())
        throw InputError(
            fmt::format("{}: {} points exceed the index range", file.string(), points));
    if (points > 0) out.points = as_vectors(values_of(grid->GetPoints()->GetData()));
    out.cells = tets_of(grid, file);

    vtkPointData* pd = grid->GetPointData();
    vtkCellData* cd = grid->GetCellData();
    out.point_arrays = arrays_of(pd);
    out.cell_arrays = arrays_of(cd);
    const auto point = [&](const char* name, int components) -> const std::vector<real>& {
        return required(out.point_arrays, pd, name, components, points, file, "point");
    };
    const auto cell = [&](const char* name) -> const std::vector<real>& {
        return required(out.cell_arrays, cd, name, 1, cells, file, "cell");
    };
    out.velocity = as_vectors(point("velocity", 3));
    out.pressure = point("pressure", 1);
    out.material = as<index_t>(point("material", 1));
    out.flags = as<std::uint8_t>(point("flags", 1));
    out.volume = point("volume", 1);
    out.normal = as_vectors(point("normal", 3));
    out.cell_volume = cell("volume");
    out.cell_material = as<index_t>(cell("material"));

    vtkDataArray* time = grid->GetFieldData()->GetArray("time");
    if (time == nullptr || time->GetNumberOfTuples() < 1)
        throw InputError(fmt::format("{}: field data 'time': missing", file.string()));
    out.time = time->GetComponent(0, 0);
    vtkDataArray* origin = grid->GetFieldData()->GetArray("origin");
    if (origin != nullptr && origin->GetNumberOfComponents() == 3 &&
        origin->GetNumberOfTuples() == 1)
        for (int k = 0; k < 3; ++k)
            out.georeference.origin[static_cast<std::size_t>(k)] = origin->GetComponent(0, k);
    if (auto* crs = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray("crs_wkt"));
        crs != nullptr && crs->GetNumberOfValues() > 0)
        out.georeference.crs_wkt = crs->GetValue(0);
    return out;
}

} // namespace frana::io

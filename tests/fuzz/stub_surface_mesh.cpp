// The fuzz build's stand-in for io/surface_mesh.cpp (which reads STL/OBJ through VTK): a case
// that names a mesh file gets the InputError a missing file would give.
#include "io/surface_mesh.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace frana::io {

std::shared_ptr<const model::TriangleSurface> load_surface(const std::filesystem::path& file) {
    throw InputError(fmt::format("{}: mesh files are not read in the fuzz build", file.string()));
}

} // namespace frana::io

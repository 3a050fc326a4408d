#include "solve/weak_surface.hpp"

namespace frana::solve {

void WeakSurface::prepare(const mesh::TetMesh& mesh, const model::ParticleCloud& cloud,
                          const StepState& state) {
    const auto x = cloud.position();
    const index_t n = state.dofs.size();
    delta_ = 0.5 * mesh.h;
    faces_.clear();
    // The elements of the step are in the pattern's order of the kept tets.
    const fem::P1Pattern& pattern = state.pattern;
    element_of_kept_.resize(static_cast<std::size_t>(pattern.tets()));
    for (index_t k = 0; k < pattern.tets(); ++k) element_of_kept_[pattern.kept_index(k)] = k;
    for (std::size_t k = 0; k < mesh.boundary_faces.size(); ++k) {
        if (!mesh.free_surface_face[k]) continue;
        const Tri& t = mesh.boundary_faces[k];
        Face f;
        for (int a = 0; a < 3; ++a) f.eq[a] = state.dofs.equation(t[a]);
        f.area = 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
        f.element = element_of_kept_[mesh.boundary_face_element[k]];
        faces_.push_back(f);
    }
    // Per equation, the faces it is on (a counting sort).
    row_start_.assign(static_cast<std::size_t>(n) + 1, 0);
    for (const Face& f : faces_)
        for (index_t eq : f.eq) ++row_start_[eq + 1];
    for (index_t eq = 0; eq < n; ++eq) row_start_[eq + 1] += row_start_[eq];
    row_faces_.resize(static_cast<std::size_t>(row_start_[n]));
    std::vector<index_t> next(row_start_.begin(), row_start_.end() - 1);
    for (std::size_t k = 0; k < faces_.size(); ++k)
        for (index_t eq : faces_[k].eq) row_faces_[next[eq]++] = static_cast<index_t>(k);
}

} // namespace frana::solve

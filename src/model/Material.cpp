#include "model/Material.hpp"

#include <stdexcept>

namespace frana::model {

std::string_view to_string(Rheology r) {
    switch (r) {
    case Rheology::newtonian:
        return "newtonian";
    case Rheology::bingham:
        return "bingham";
    case Rheology::frictional:
        return "frictional";
    }
    return "?";
}

index_t MaterialTable::add(Material m) {
    if (find(m.name) != invalid_index)
        throw std::invalid_argument("material '" + m.name + "' is defined twice");
    materials_.push_back(std::move(m));
    return size() - 1;
}

index_t MaterialTable::find(std::string_view name) const {
    for (std::size_t i = 0; i < materials_.size(); ++i)
        if (materials_[i].name == name) return static_cast<index_t>(i);
    return invalid_index;
}

bool MaterialTable::has_water() const {
    for (const auto& m : materials_)
        if (m.water) return true;
    return false;
}

std::string MaterialTable::names() const {
    std::string out;
    for (const auto& m : materials_) out += (out.empty() ? "" : ", ") + m.name;
    return out;
}

} // namespace frana::model

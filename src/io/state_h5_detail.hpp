#pragma once
// What the state file's writer and reader (io/state_h5_write.cpp, io/state_h5_read.cpp) share:
// the format name, the checks of what a state may hold and the content hash. A private header of
// src/io.
#include <cstddef>
#include <span>
#include <string>

#include "core/types.hpp"
#include "io/state_h5.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::io::state_h5 {

static_assert(sizeof(model::Flags) == 1, "flags are written as uint8");

inline constexpr const char* format_name = "frana-state";

/// Why these material ids cannot go with `n_names` material names; empty if they can.
std::string bad_material(std::span<const index_t> material, std::size_t n_names);
/// Why `a` cannot be stored as /solver/NAME; empty if it can.
std::string bad_solver_array(const SolverArray& a);
/// Why `name` cannot be an HDF5 link name of ours; empty if it can.
std::string bad_link_name(const std::string& name, const char* what);

/// FNV-1a over the data of a state (StateHeader time/step/dt, the particle arrays, the solver
/// arrays and the text lists in the order given): the content_hash attribute.
std::string content_hash(const StateHeader& h, const model::ParticleCloud& cloud,
                         std::span<const SolverArray> solver, std::span<const TextList> text);

} // namespace frana::io::state_h5

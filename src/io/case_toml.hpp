#pragma once
// The case file (docs/design.md section 5): a strict reader of its TOML into a validated CaseSpec.
// Unknown keys, wrong types, non-finite numbers and out-of-range values are errors; a key left
// out keeps the default declared in model/CaseSpec.hpp. Every error is one InputError line
// "FILE: KEY: problem (expected ...)", with keys written as paths: `numerics.spacing`,
// `material[2].density`, `wall[1].plane.normal`. Entries of [[material]], [[block]], [[wall]]
// and [[probe]] are numbered from 1 as they appear in the file, and so are vector components
// (`gravity[3]` is gz) and a force probe's `wall`; CaseSpec holds 0-based indices. A TOML syntax
// error reads "FILE:LINE:COLUMN: invalid TOML: ...".
// [resolution] lists named resolutions (`quick = {spacing = 0.025, dt = 2.5e-3}`) that set
// numerics.spacing and time.dt, dt_max, end; one of them is applied (the `--resolution` flag's,
// else `default`, else the first listed) and every one is checked. Their keys read
// `resolution.quick.dt`; a name the case does not list reads "FILE: --resolution: ...".
#include <filesystem>
#include <string_view>

#include "model/CaseSpec.hpp"

namespace frana::io {

/// Reads and validates a case file, with the resolution named `resolution` applied (empty: the
/// case's default). Throws frana::InputError with one line "FILE: KEY: problem (expected ...)";
/// "FILE: cannot read the case file" if it cannot be read.
[[nodiscard]] model::CaseSpec load_case(const std::filesystem::path& file,
                                        std::string_view resolution = {});

/// Same from text; `file` is used in messages and as CaseSpec::file (relative paths in the case
/// resolve from its folder).
[[nodiscard]] model::CaseSpec parse_case(std::string_view text, const std::filesystem::path& file,
                                         std::string_view resolution = {});

} // namespace frana::io

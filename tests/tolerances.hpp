#pragma once
// Moved to tests/common/tolerances.hpp; this path stays for includes written before the move.
#include "common/tolerances.hpp"

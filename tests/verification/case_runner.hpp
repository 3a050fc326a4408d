#pragma once
// Moved to tests/common/case_runner.hpp; this path stays for includes written before the move.
#include "common/case_runner.hpp"

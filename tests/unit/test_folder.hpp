#pragma once
// Moved to tests/common/test_folder.hpp; this path stays for includes written before the move.
#include "common/test_folder.hpp"

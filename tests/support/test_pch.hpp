// Build-time helper: the precompiled header of every non-CGAL test (tests/CMakeLists.txt). It
// holds what nearly every test file parses first — GoogleTest, Eigen — and the extern-template
// declarations of support/extern_templates.hpp. Test files still include what they use.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "support/extern_templates.hpp"

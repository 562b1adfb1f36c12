// Explicit instantiation definitions for tests/support/extern_templates.hpp (see there).
#define GRASPKIT_TEST_DEFINE_INSTANCES 1
#include "support/extern_templates.hpp"

// The other groups are compiled in their own files: declare them extern first.
GRASPKIT_TEST_INSTANCES_QUICKHULL_23(extern)
GRASPKIT_TEST_INSTANCES_QUICKHULL_45(extern)
GRASPKIT_TEST_INSTANCES_ORIGIN_QUERY(extern)
GRASPKIT_TEST_INSTANCES_QUALITY(extern)
GRASPKIT_TEST_INSTANCES_QUICKHULL()

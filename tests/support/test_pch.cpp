// Owner of the tests' precompiled header (support/test_pch.hpp); compiles nothing else.

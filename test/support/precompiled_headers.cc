// The unit that builds the tests' precompiled headers (test/CMakeLists.txt).

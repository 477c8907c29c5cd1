// The holder of the tests' precompiled header (tests/CMakeLists.txt); it defines nothing.

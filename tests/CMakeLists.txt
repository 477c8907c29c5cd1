# One gtest executable per tests/<module>/<unit>_test.cpp, named test_<module>_<unit>.
# Tests longer than a few seconds carry the label `long` (CI skips them) via
# tests/<module>/<unit>_test.long (an empty marker file next to the source).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE FZLMI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)

# The headers nearly every test parses (gtest alone is ~40% of a small test's compile time),
# precompiled once and reused by every test (REUSE_FROM needs the same flags, definitions and
# include directories, so the holder is configured as each test is). Tests still include what
# they use; the precompiled header only makes it cheaper. docs/performance.md, "Build time".
set(FZLMI_TEST_INCLUDES ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests ${ARB_INCLUDE_DIR} ${FLINT_INCLUDE_DIR})
set(FZLMI_TEST_LIBS fzlmi_internal fzlmi_warnings GTest::gtest GTest::gmock GTest::gtest_main
                    yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
set(FZLMI_TEST_DEFINITIONS
    FZLMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FZLMI_SHARED_DIR="${FZLMI_SHARED_DIR}"
    FZLMI_CLI="$<TARGET_FILE:fzlmi_cli>"
    FZLMI_SHARED_LIBRARY="$<TARGET_FILE:fzlmi>")
# GCC only (the Release suite of scripts/test); the clang sanitizer build compiles each test
# whole. With the precompiled header GCC 12 reports its known false positives on std::string's
# inlined memcpy (-Warray-bounds, -Wstringop-overflow, -Wstringop-overread, -Wrestrict, all at
# libstdc++'s char_traits.h:431), which it suppresses without one, so those four are off for
# the tests.
set(FZLMI_TEST_PCH OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(FZLMI_TEST_PCH ON)
  add_library(fzlmi_test_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/precompiled.cpp)
  target_include_directories(fzlmi_test_pch PRIVATE ${FZLMI_TEST_INCLUDES})
  target_link_libraries(fzlmi_test_pch PRIVATE ${FZLMI_TEST_LIBS})
  target_compile_definitions(fzlmi_test_pch PRIVATE ${FZLMI_TEST_DEFINITIONS})
  target_compile_options(fzlmi_test_pch PRIVATE -Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread -Wno-restrict)
  target_precompile_headers(fzlmi_test_pch PRIVATE
    <gtest/gtest.h> <gmock/gmock.h> <Eigen/Dense> <nlohmann/json.hpp>
    <algorithm> <cmath> <filesystem> <fstream> <limits> <random> <regex> <set> <sstream> <string> <vector>)
endif()

foreach(src ${FZLMI_TEST_SOURCES})
  get_filename_component(unit ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(module ${dir} NAME)
  string(REGEX REPLACE "_test$" "" unit ${unit})
  set(target test_${module}_${unit})
  add_executable(${target} ${src})
  target_include_directories(${target} PRIVATE ${FZLMI_TEST_INCLUDES})
  target_link_libraries(${target} PRIVATE ${FZLMI_TEST_LIBS})
  target_compile_definitions(${target} PRIVATE ${FZLMI_TEST_DEFINITIONS})
  if(FZLMI_TEST_PCH)
    target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread -Wno-restrict)
    target_precompile_headers(${target} REUSE_FROM fzlmi_test_pch)
  endif()
  add_dependencies(${target} fzlmi_cli)
  set(labels ${module})
  if(EXISTS ${dir}/${unit}_test.long)
    list(APPEND labels long)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}"
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# The KDL oracle (KDL and kdl_parser, tests only) for the chain-dynamics tests.
if(TARGET fzlmi_kdl_oracle)
  foreach(target test_robot_chain_kdl)
    if(TARGET ${target})
      target_link_libraries(${target} PRIVATE fzlmi_kdl_oracle)
    endif()
  endforeach()
endif()

# Script-driven tests (shell), one per tests/<module>/*.cmake-test.sh is not used;
# scripted end-to-end checks are added here by name.
add_test(NAME package_find_package
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -P ${CMAKE_CURRENT_SOURCE_DIR}/package/find_package_test.cmake)
set_tests_properties(package_find_package PROPERTIES LABELS "package" TIMEOUT 300)

cmake_minimum_required(VERSION 3.25)
project(fzlmi VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Observer-based fuzzy adaptive control of manipulators: LMI certification and simulation")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FZLMI_BUILD_TESTS "Build the gtest suite" ON)
option(FZLMI_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FZLMI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FZLMI_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
option(FZLMI_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

# ccache, when present, makes rebuilds in several build folders cheap (the sloppiness lets it
# cache the compilations that use a precompiled header: ccache's manual, "Precompiled headers").
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${CCACHE_PROGRAM})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- dependencies (Debian 12 packages; scripts/install-deps installs them) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
# SHA-256 of the canonical config a certificate is bound to (io/digest).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Arb (ball arithmetic, rigorous enclosures: src/core/ball.hpp) and FLINT, which it is built on;
# Debian's libflint-arb-dev names the library flint-arb.
find_path(ARB_INCLUDE_DIR arb.h PATH_SUFFIXES arb flint REQUIRED)
find_path(FLINT_INCLUDE_DIR flint/flint.h REQUIRED)
find_library(ARB_LIBRARY NAMES flint-arb arb REQUIRED)
find_library(FLINT_LIBRARY flint REQUIRED)
# GMP and MPFR, which FLINT and Arb are built on (libflint-dev depends on both): the static
# fzlmi_internal calls their inline functions directly, so its users link them by name.
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
# URDF: urdfdom parses robot descriptions (robot/urdf_chain), tinyxml2 gives the line of an
# element for error messages (urdfdom reports none). Both linked PRIVATE.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
# KDL and kdl_parser: the tests' independent oracle for the chain dynamics, never linked by the
# library. kdl_parser's pkg-config file requires ROS packages Debian does not ship as .pc
# files, so it is found by name.
pkg_check_modules(OROCOS_KDL IMPORTED_TARGET orocos-kdl)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_library(KDL_PARSER_LIBRARY kdl_parser)
if(OROCOS_KDL_FOUND AND KDL_PARSER_INCLUDE_DIR AND KDL_PARSER_LIBRARY)
  add_library(fzlmi_kdl_oracle INTERFACE)
  target_include_directories(fzlmi_kdl_oracle INTERFACE ${KDL_PARSER_INCLUDE_DIR})
  target_link_libraries(fzlmi_kdl_oracle INTERFACE ${KDL_PARSER_LIBRARY} PkgConfig::OROCOS_KDL)
elseif(FZLMI_BUILD_TESTS)
  message(FATAL_ERROR "the tests need KDL and kdl_parser (liborocos-kdl-dev, libkdl-parser-dev: scripts/install-deps)")
endif()

# ---- warnings and sanitizers for the project's own code ----
add_library(fzlmi_warnings INTERFACE)
target_compile_options(fzlmi_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(FZLMI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FZLMI_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FZLMI_NATIVE)
  add_compile_options(-march=native)
endif()

# glibc's vector math library (libmvec: sin, cos, exp of two or four lanes per call) for the
# simulation's hot path (src/core/vector_math.hpp, docs/architecture.md). g++ links it through
# libm's linker script; where it does not link, the scalar libm is used instead.
include(CheckCXXSourceCompiles)
check_cxx_source_compiles("
#include <immintrin.h>
extern \"C\" __m128d _ZGVbN2v_exp(__m128d);
extern \"C\" __m128d _ZGVbN2v_sin(__m128d);
extern \"C\" __m128d _ZGVbN2v_cos(__m128d);
extern \"C\" __attribute__((target(\"avx2\"))) __m256d _ZGVdN4v_exp(__m256d);
extern \"C\" __attribute__((target(\"avx2\"))) __m256d _ZGVdN4v_sin(__m256d);
extern \"C\" __attribute__((target(\"avx2\"))) __m256d _ZGVdN4v_cos(__m256d);
__attribute__((target(\"avx2\"))) double Wide() {
  double o[4];
  _mm256_storeu_pd(o, _mm256_add_pd(_ZGVdN4v_exp(_mm256_set1_pd(1.0)), _mm256_add_pd(_ZGVdN4v_sin(_mm256_set1_pd(1.0)), _ZGVdN4v_cos(_mm256_set1_pd(1.0)))));
  return o[0];
}
int main(int argc, char**) {
  double o[2];
  _mm_storeu_pd(o, _mm_add_pd(_ZGVbN2v_exp(_mm_set1_pd(1.0)), _mm_add_pd(_ZGVbN2v_sin(_mm_set1_pd(1.0)), _ZGVbN2v_cos(_mm_set1_pd(1.0)))));
  return argc > 5 ? static_cast<int>(Wide()) : (o[0] > 2.0 ? 0 : 1);
}" FZLMI_LIBMVEC_LINKS)
if(NOT FZLMI_LIBMVEC_LINKS)
  add_compile_definitions(FZLMI_NO_LIBMVEC)
endif()

# ---- the library: every src/<module>/*.cpp ----
# Compiled once, with hidden visibility (include/fzlmi/core/export.hpp: only what a public
# header declares is exported), into two libraries: the shared `fzlmi`, installed and used by
# the command line and by consumers, and the static `fzlmi_internal` that the tests, benches
# and fuzz targets link, since they also call the private units of src/ (the same objects:
# what they test is what ships).
file(GLOB_RECURSE FZLMI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
set(FZLMI_PRIVATE_LIBS yaml-cpp nlohmann_json::nlohmann_json NLopt::nlopt PkgConfig::IPOPT
    ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${ARB_LIBRARY} ${FLINT_LIBRARY} OpenSSL::Crypto PkgConfig::URDFDOM PkgConfig::TINYXML2 Threads::Threads)
add_library(fzlmi_objects OBJECT ${FZLMI_SOURCES})
set_target_properties(fzlmi_objects PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                               VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(fzlmi_objects
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR} ${ARB_INCLUDE_DIR} ${FLINT_INCLUDE_DIR})
target_link_libraries(fzlmi_objects PUBLIC Eigen3::Eigen PRIVATE fzlmi_warnings ${FZLMI_PRIVATE_LIBS})
target_compile_definitions(fzlmi_objects PRIVATE FZLMI_VERSION="${PROJECT_VERSION}")
# Calls inside the library bind to the library's own definitions (no interposition of its
# symbols by another object): GCC may then inline them and the linker calls them directly,
# not through the PLT (the batched simulation was 1.3x slower without the first flag:
# docs/performance.md).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(fzlmi_objects PRIVATE -fno-semantic-interposition)
endif()

add_library(fzlmi SHARED $<TARGET_OBJECTS:fzlmi_objects>)
add_library(fzlmi::fzlmi ALIAS fzlmi)
set_target_properties(fzlmi PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                       EXPORT_NAME fzlmi)
target_include_directories(fzlmi
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fzlmi PUBLIC Eigen3::Eigen PRIVATE ${FZLMI_PRIVATE_LIBS})
target_link_options(fzlmi PRIVATE -Wl,-Bsymbolic-functions)

add_library(fzlmi_internal STATIC $<TARGET_OBJECTS:fzlmi_objects>)
target_include_directories(fzlmi_internal PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fzlmi_internal PUBLIC Eigen3::Eigen ${FZLMI_PRIVATE_LIBS} ${MPFR_LIBRARY} ${GMP_LIBRARY})

# ---- the command line: apps/fzlmi/*.cpp, one file per subcommand ----
file(GLOB FZLMI_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/fzlmi/*.cpp)
add_executable(fzlmi_cli ${FZLMI_APP_SOURCES})
set_target_properties(fzlmi_cli PROPERTIES OUTPUT_NAME fzlmi)
target_include_directories(fzlmi_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fzlmi_cli PRIVATE fzlmi fzlmi_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
                                        yaml-cpp Threads::Threads)

# ---- install and package config: find_package(fzlmi) ----
install(TARGETS fzlmi EXPORT fzlmiTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS fzlmi_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fzlmi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fzlmiTargets NAMESPACE fzlmi:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fzlmi)
configure_package_config_file(cmake/fzlmiConfig.cmake.in ${PROJECT_BINARY_DIR}/fzlmiConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fzlmi)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fzlmiConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fzlmiConfig.cmake ${PROJECT_BINARY_DIR}/fzlmiConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fzlmi)

# Where tests and benches find the repository's data and ../shared (SDPLIB, SPEC).
get_filename_component(FZLMI_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

if(FZLMI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FZLMI_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(FZLMI_BUILD_BENCH)
  add_subdirectory(bench)
endif()

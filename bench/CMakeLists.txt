# One Google Benchmark program per bench/*_bench.cpp, named bench_<name>.
find_package(benchmark REQUIRED)
file(GLOB FZLMI_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${FZLMI_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" name ${name})
  add_executable(bench_${name} ${src})
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${ARB_INCLUDE_DIR} ${FLINT_INCLUDE_DIR})
  target_link_libraries(bench_${name} PRIVATE fzlmi_internal benchmark::benchmark Threads::Threads)
  target_compile_definitions(bench_${name} PRIVATE
    FZLMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FZLMI_SHARED_DIR="${FZLMI_SHARED_DIR}")
endforeach()

# libFuzzer targets (clang only): configure with
#   CC=clang CXX=clang++ cmake -DFZLMI_FUZZ=ON -DFZLMI_BUILD_TESTS=OFF ...
# Each tests/fuzz/<name>_fuzz.cpp becomes fuzz_<name>, with its seed corpus in
# tests/fuzz/corpus/<name>/ and a ctest `fuzz_<name>` (label `fuzz`) that runs it for
# FZLMI_FUZZ_SECONDS (default 60). Crashes found are kept in tests/fuzz/regressions/<name>/
# and replayed by the normal test suite (tests/fuzz/regressions_test.cpp).
set(FZLMI_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz ctest runs")
file(GLOB FZLMI_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${FZLMI_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${name})
  add_executable(fuzz_${name} ${src})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fuzz_${name} PRIVATE fzlmi_internal)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${corpus} ${FZLMI_FUZZ_SECONDS})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endforeach()

# libFuzzer harnesses of the readers (tests/fuzz/README.md): clang only, built when
# GRANPACK_FUZZ is on (tools/test.sh --sanitize builds them into build-sanitize/, where
# everything is built with -fsanitize=address,undefined, and the readers' sources with
# -fsanitize=fuzzer-no-link too: CMakeLists.txt, GRANPACK_FUZZED_SOURCES).
file(GLOB GRANPACK_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${GRANPACK_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE granpack_solvers)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

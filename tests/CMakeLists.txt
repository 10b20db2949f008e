find_package(doctest REQUIRED)
include(doctest)

# Unit and physics tests: one doctest binary, each TEST_CASE its own ctest entry.
file(GLOB GRANPACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(granpack_tests ${GRANPACK_TEST_SOURCES})
target_include_directories(granpack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granpack_tests PRIVATE granpack_solvers doctest::doctest)
target_compile_definitions(granpack_tests PRIVATE
  GRANPACK_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GRANPACK_CLI="$<TARGET_FILE:granpack_cli>")
doctest_discover_tests(granpack_tests TEST_LIST granpack_unit_tests)
# The label "sanitize" (CI's sanitizer pass) on the unit tests: tests/sanitize_labels.cmake.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_SOURCE_DIR}/sanitize_labels.cmake)

# CLI-level tests: shell scripts that drive build/granpack. Labelled "sanitize" (CI's
# sanitizer pass) but these: long physics runs and the scripts that drive another program
# (Slurm, MPI LAMMPS, Python) more than granpack's readers, writers and error paths; and
# resume_fixtures, whose tables are the GCC Release build's to the last printed digit:
# under clang at -O1 level 0's residual already differs in round-off (3.4e-11 against
# 2.6e-11) and the cycle's path parts at level 2, in a fresh run as in the resumed one.
# relax_strain (five back-ends at a strained cell, 400 s instrumented, the stage's longest):
# the strained equilibria are in the label through the unit cases "moduli: diagonal entries
# against central differences of strained equilibria".
set(GRANPACK_UNSANITIZED_CLI_TESTS analyze_tables ipopt_options lammps_export predict
    relax_dilate relax_strain replay_levels resume_fixtures slurm_ensemble)
file(GLOB GRANPACK_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${GRANPACK_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:granpack_cli>)
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  if(NOT name IN_LIST GRANPACK_UNSANITIZED_CLI_TESTS)
    set_tests_properties(cli.${name} PROPERTIES LABELS sanitize)
  endif()
endforeach()

# Python tests (tools/python): pytest on build/python, one ctest entry per file. pytest's
# exit code 5 (no test collected) is non-zero, so ctest counts it as a failure.
if(GRANPACK_HAVE_PYTHON)
  file(GLOB GRANPACK_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(script ${GRANPACK_PYTHON_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${GRANPACK_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${script})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRANPACK_CLI=$<TARGET_FILE:granpack_cli>;MPLBACKEND=Agg")
  endforeach()
elseif(NOT GRANPACK_PYTHON)  # the sanitizer build (CMakeLists.txt, GRANPACK_PYTHON)
  add_test(NAME python.module COMMAND sh -c "echo 'python tests skipped: GRANPACK_PYTHON=OFF \
(the sanitizer build: an ASan module needs an instrumented interpreter)'; exit 77")
  set_tests_properties(python.module PROPERTIES SKIP_RETURN_CODE 77)
else()  # said in the suite's summary, not silently left out
  add_test(NAME python.module COMMAND sh -c "echo 'python tests skipped: the module was not \
built (pybind11 or /usr/bin/python3 missing at configure; Debian: pybind11-dev \
python3-pybind11, installed by tools/setup.sh)'; exit 77")
  set_tests_properties(python.module PROPERTIES SKIP_RETURN_CODE 77)
endif()

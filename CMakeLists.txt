cmake_minimum_required(VERSION 3.18)
project(granpack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANPACK_OPENMP "DEM pair loop in OpenMP threads (--threads), if OpenMP is found" ON)
option(GRANPACK_BENCHMARKS "Build the Google Benchmark kernels in tools/bench" OFF)
option(GRANPACK_TESTS "Build the doctest suite" ON)
option(GRANPACK_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang)" OFF)
# The sanitizer build (tools/test.sh --sanitize) sets it OFF: Debian's uninstrumented python3
# cannot load an ASan module without preloading clang's shared runtime, which the
# statically instrumented CLI the Python tests call then refuses.
option(GRANPACK_PYTHON "Build the Python module (tools/python) if pybind11 is found" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)  # spherical harmonics (analysis/bond_order)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# No contraction of a*b+c into fma: the error-free sums of lib/model/fine_position.hpp
# (double-double positions) rely on every product and sum being rounded separately.
add_compile_options(-ffp-contract=off)

# One library per layer of DESIGN.md; lib/ never includes solvers/ or tools/.
file(GLOB_RECURSE GRANPACK_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/*.cpp)
add_library(granpack STATIC ${GRANPACK_LIB_SOURCES})
target_include_directories(granpack PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(granpack PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::GSL)

file(GLOB_RECURSE GRANPACK_SOLVER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/solvers/*.cpp)
add_library(granpack_solvers STATIC ${GRANPACK_SOLVER_SOURCES})
target_include_directories(granpack_solvers PUBLIC ${PROJECT_SOURCE_DIR}/solvers)
target_link_libraries(granpack_solvers PUBLIC granpack)
# The DEM's normal pass vectorises its square roots only when sqrt need not set errno (the
# values are the same: IEEE square roots either way).
set_source_files_properties(${PROJECT_SOURCE_DIR}/solvers/dem/dem_solver.cpp PROPERTIES
                            COMPILE_OPTIONS -fno-math-errno)
# The tangential pass also forms both sides of a select (a division or a square root whose
# result may be discarded), which GCC does only when FP exceptions are not watched: the
# same IEEE values, no flag that anyone reads.
set_source_files_properties(${PROJECT_SOURCE_DIR}/lib/contact/tangential_pass.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

# Optional back-ends, guarded in one place (STYLE.md 7).
pkg_check_modules(CHOLMOD IMPORTED_TARGET cholmod)
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(UMFPACK_LIBRARY umfpack)
find_library(SPQR_LIBRARY spqr)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
if(SUITESPARSE_INCLUDE_DIR AND CHOLMOD_LIBRARY AND UMFPACK_LIBRARY)
  target_include_directories(granpack_solvers PUBLIC ${SUITESPARSE_INCLUDE_DIR})
  target_link_libraries(granpack_solvers PUBLIC ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY}
                        ${SPQR_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
  target_compile_definitions(granpack_solvers PUBLIC GRANPACK_HAVE_SUITESPARSE=1)
  # Single-precision BLAS/LAPACK for the preconditioner's float factorisation
  # (solvers/newton/single_precision_factor.cpp); CHOLMOD uses the same libraries.
  find_package(LAPACK REQUIRED)
  target_link_libraries(granpack_solvers PUBLIC LAPACK::LAPACK)
endif()
# Spectra (header-only): shift-invert Lanczos of the stability certificate (solvers/moduli).
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h)
if(SPECTRA_INCLUDE_DIR)
  target_include_directories(granpack_solvers PUBLIC ${SPECTRA_INCLUDE_DIR})
  target_compile_definitions(granpack_solvers PUBLIC GRANPACK_HAVE_SPECTRA=1)
endif()
pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
if(IPOPT_FOUND)
  target_link_libraries(granpack_solvers PUBLIC PkgConfig::IPOPT)
  target_compile_definitions(granpack_solvers PUBLIC GRANPACK_HAVE_IPOPT=1)
endif()
pkg_check_modules(NLOPT IMPORTED_TARGET nlopt)
if(NLOPT_FOUND)
  target_link_libraries(granpack_solvers PUBLIC PkgConfig::NLOPT)
  target_compile_definitions(granpack_solvers PUBLIC GRANPACK_HAVE_NLOPT=1)
endif()

# Python module (tools/python): pybind11 over the library, built into build/python with
# Debian's interpreter (/usr/bin/python3, not whatever python3 is first on PATH). The
# static libraries are then position-independent, so that the module can link them.
set(GRANPACK_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python of the granpack module")
if(GRANPACK_PYTHON AND EXISTS ${GRANPACK_PYTHON_EXECUTABLE})
  set(PYTHON_EXECUTABLE ${GRANPACK_PYTHON_EXECUTABLE})
  set(Python_EXECUTABLE ${GRANPACK_PYTHON_EXECUTABLE})
  find_package(Python COMPONENTS Interpreter Development QUIET)
  find_package(pybind11 CONFIG QUIET)
endif()
if(pybind11_FOUND)
  set_target_properties(granpack granpack_solvers PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(GRANPACK_HAVE_PYTHON ON)
elseif(GRANPACK_PYTHON)
  message(STATUS "granpack: pybind11 or ${GRANPACK_PYTHON_EXECUTABLE} not found, no Python module "
                 "(Debian: pybind11-dev python3-pybind11)")
endif()

if(GRANPACK_OPENMP)
  find_package(OpenMP)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(granpack_solvers PUBLIC OpenMP::OpenMP_CXX)
    # OpenMP is for the DEM pair loop only: Eigen would otherwise thread its dense
    # products (the Newton solver's Schur complements) with one thread per core, which
    # changes the round-off, and so the bits, from one machine to another.
    target_compile_definitions(granpack_solvers PUBLIC EIGEN_DONT_PARALLELIZE)
  endif()
endif()

file(GLOB GRANPACK_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/cli/*.cpp)
add_executable(granpack_cli ${GRANPACK_CLI_SOURCES})
set_target_properties(granpack_cli PROPERTIES OUTPUT_NAME granpack
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(granpack_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
target_link_libraries(granpack_cli PRIVATE granpack_solvers CLI11::CLI11)

if(GRANPACK_HAVE_PYTHON)
  add_subdirectory(tools/python)
endif()

if(GRANPACK_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The harnesses' coverage (libFuzzer's edge counters and comparison traces) on the code
# they read with only: the readers, the model they fill, the cycle and ensemble JSON. On
# the whole library it slowed the sanitizer build's physics tests (Eigen's inner loops)
# for no harness's benefit.
if(GRANPACK_FUZZ)
  file(GLOB GRANPACK_FUZZED_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/io/*.cpp
       ${PROJECT_SOURCE_DIR}/lib/model/*.cpp)
  list(APPEND GRANPACK_FUZZED_SOURCES ${PROJECT_SOURCE_DIR}/solvers/protocol/cycle_run.cpp
       ${PROJECT_SOURCE_DIR}/solvers/protocol/ensemble.cpp
       ${PROJECT_SOURCE_DIR}/solvers/protocol/result_json.cpp)
  set_property(SOURCE ${GRANPACK_FUZZED_SOURCES} APPEND PROPERTY COMPILE_OPTIONS
               -fsanitize=fuzzer-no-link)
  add_subdirectory(tests/fuzz)
endif()

if(GRANPACK_BENCHMARKS)
  add_subdirectory(tools/bench)
endif()

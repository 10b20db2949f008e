# Google Benchmark kernels (cmake -DGRANPACK_BENCHMARKS=ON). Whole-run benchmarks are the
# scripts beside this file.
find_package(benchmark REQUIRED)
add_executable(granpack_bench_kernels kernels.cpp)
target_link_libraries(granpack_bench_kernels PRIVATE granpack_solvers benchmark::benchmark)
set_target_properties(granpack_bench_kernels PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

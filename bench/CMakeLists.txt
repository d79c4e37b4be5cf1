# Benchmarks measure and print throughput; nothing here asserts on time.
add_executable(bench_ensemble bench_ensemble.cpp)
target_link_libraries(bench_ensemble PRIVATE qflow_polymer OpenMP::OpenMP_CXX)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE qflow_polymer benchmark::benchmark)

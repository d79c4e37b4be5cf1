# Benchmarks measure and print throughput; nothing here asserts on time.
add_executable(bench_ensemble bench_ensemble.cpp)
target_link_libraries(bench_ensemble PRIVATE qflow_polymer OpenMP::OpenMP_CXX)

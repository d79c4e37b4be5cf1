# Benchmarks measure and print throughput; nothing here asserts on time.
add_executable(bench_ensemble bench_ensemble.cpp)
target_link_libraries(bench_ensemble PRIVATE qflow_polymer OpenMP::OpenMP_CXX)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE qflow_polymer benchmark::benchmark)

# Grid methods on start-up Couette flow: BCF grid-point-field-steps/s, CONNFFESSIT dumbbell-steps/s.
add_executable(bench_grid bench_grid.cpp)
target_link_libraries(bench_grid PRIVATE qflow_bcf OpenMP::OpenMP_CXX)

add_executable(bench_sph bench_sph.cpp)
target_link_libraries(bench_sph PRIVATE qflow_particles qflow_continuum OpenMP::OpenMP_CXX)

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

# The SDPD pair noise (particles/thermal_noise.h) in the pair loop's lane form: normals/s per core.
add_executable(bench_thermal_noise bench_thermal_noise.cpp)
target_link_libraries(bench_thermal_noise PRIVATE qflow_particles)
target_compile_options(bench_thermal_noise PRIVATE -fno-math-errno)

# The standard-error estimators (compare/statistics.h): microseconds per observable's window.
add_executable(bench_statistics bench_statistics.cpp)
target_link_libraries(bench_statistics PRIVATE qflow_compare benchmark::benchmark)

# The collectives of one run over MPI ranks, microseconds per call (mpirun -n R bench_ranks).
add_executable(bench_ranks bench_ranks.cpp)
target_link_libraries(bench_ranks PRIVATE qflow_polymer)

# The SPH fluid over MPI ranks at equal particles per core: per-rank efficiency and the halo's
# share of a step (mpirun -n R bench_sph_ranks).
add_executable(bench_sph_ranks bench_sph_ranks.cpp)
target_link_libraries(bench_sph_ranks PRIVATE qflow_particles nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)

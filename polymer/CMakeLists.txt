# polymer/: what every method shares. Springs, the counter-based noise, dumbbell SDE steppers,
# the Kramers stress of an ensemble, and the analytic references. Knows nothing of particles
# or grids.
add_library(qflow_polymer
  noise.cpp
  stepper.cpp
  references.cpp
  ensemble.cpp
)
target_include_directories(qflow_polymer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qflow_polymer PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX qflow_ranks PRIVATE qflow_random123)

# particles/: SPH fluid particles carrying dumbbells (the seed paper's model): the Lucy kernel,
# periodic and Lees–Edwards boxes, cell and neighbour lists, and the fluid (isothermal, or the
# non-isothermal GENERIC model): its viscous coefficients, parameters and time step, and the
# fluid composed in fluid.cpp from the concepts of fluid/ (fluid/particles_of.h lists them).
add_library(qflow_particles
  neighbours.cpp
  viscous.cpp
  time_step.cpp
  parameters.cpp
  fluid.cpp
  walls.cpp
  bricks.cpp
)
target_include_directories(qflow_particles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qflow_particles PUBLIC qflow_polymer qflow_ranks Eigen3::Eigen OpenMP::OpenMP_CXX)
# sqrt without errno: lets the pair loop vectorise (no branch to a libm call per pair).
target_compile_options(qflow_particles PRIVATE -fno-math-errno)

# bcf/: Brownian configuration fields and grid CONNFFESSIT ensembles on the continuum grids.
add_library(qflow_bcf
  dumbbell_grid.cpp
  stochastic_couette.cpp
)
target_include_directories(qflow_bcf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qflow_bcf PUBLIC qflow_continuum qflow_polymer OpenMP::OpenMP_CXX)

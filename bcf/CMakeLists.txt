# bcf/: Brownian configuration fields and grid CONNFFESSIT ensembles on the continuum grids.
# Its sources arrive with the grid-methods issue.
add_library(qflow_bcf INTERFACE)
target_link_libraries(qflow_bcf INTERFACE qflow_continuum qflow_polymer)

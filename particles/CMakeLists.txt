# particles/: SPH fluid particles carrying dumbbells (the seed paper's model).
# Its sources arrive with the SPH issue; the target exists so that the layout and the
# dependency direction (particles -> polymer) are fixed from the start.
add_library(qflow_particles INTERFACE)
target_link_libraries(qflow_particles INTERFACE qflow_polymer)

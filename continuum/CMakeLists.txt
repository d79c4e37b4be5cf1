# continuum/: the 1D Couette grid and momentum solver, the conformation-tensor solver
# (Oldroyd-B, FENE-P; time integration with SUNDIALS ARKODE) and the exact Oldroyd-B start-up.
add_library(qflow_continuum
  sundials.cpp
  couette.cpp
  conformation.cpp
  startup_reference.cpp
)
target_include_directories(qflow_continuum PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qflow_continuum PUBLIC qflow_polymer
                      SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial)

# continuum/: the 1D Couette grid and momentum solver, the conformation-tensor solver
# (Oldroyd-B, FENE-P; time integration with SUNDIALS ARKODE), the same solver for one cell in a
# homogeneous flow, and the exact Oldroyd-B start-up.
add_library(qflow_continuum
  sundials.cpp
  arkode.cpp
  couette.cpp
  conformation.cpp
  homogeneous.cpp
  startup_reference.cpp
)
target_include_directories(qflow_continuum PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qflow_continuum PUBLIC qflow_polymer
                      SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial)

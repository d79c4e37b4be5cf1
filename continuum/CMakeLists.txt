# continuum/: grids, spectral operators (FFTW), the momentum and conformation-tensor solvers
# (SUNDIALS). Its sources arrive with the grid-methods issue.
add_library(qflow_continuum INTERFACE)
target_link_libraries(qflow_continuum INTERFACE qflow_polymer PkgConfig::FFTW3
                      SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial)

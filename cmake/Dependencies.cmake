# Every dependency is a Debian 12 package. A missing one stops the configure step with the
# name of the package that provides it (scripts/install-deps.sh installs them all).

function(qflow_missing what package)
  message(FATAL_ERROR "qflow: ${what} not found. Install the Debian package '${package}' "
                      "(apt-get install ${package}), or run scripts/install-deps.sh.")
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  qflow_missing("Eigen 3.4" libeigen3-dev)
endif()

find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  qflow_missing("pkg-config" pkg-config)
endif()

pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET fftw3)
if(NOT FFTW3_FOUND)
  qflow_missing("FFTW 3" libfftw3-dev)
endif()

find_package(SUNDIALS 6 QUIET COMPONENTS arkode cvode nvecserial)
if(NOT SUNDIALS_FOUND)
  qflow_missing("SUNDIALS 6" libsundials-dev)
endif()

find_package(HDF5 QUIET COMPONENTS C)
if(NOT HDF5_FOUND)
  qflow_missing("HDF5 (C library)" libhdf5-dev)
endif()

find_package(tomlplusplus 3 QUIET)
if(NOT TARGET tomlplusplus::tomlplusplus)
  qflow_missing("toml++ 3" libtomlplusplus-dev)
endif()

find_package(CLI11 2 QUIET)
if(NOT TARGET CLI11::CLI11)
  qflow_missing("CLI11 2" libcli11-dev)
endif()

find_package(nlohmann_json 3 QUIET)
if(NOT TARGET nlohmann_json::nlohmann_json)
  qflow_missing("nlohmann-json 3" nlohmann-json3-dev)
endif()

find_path(RANDOM123_INCLUDE_DIR Random123/philox.h)
if(NOT RANDOM123_INCLUDE_DIR)
  qflow_missing("Random123 (Random123/philox.h)" librandom123-dev)
endif()
add_library(qflow_random123 INTERFACE)
target_include_directories(qflow_random123 SYSTEM INTERFACE ${RANDOM123_INCLUDE_DIR})

# Header-only; the report renders its page from a Mustache template with it.
find_path(KAINJOW_MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp)
if(NOT KAINJOW_MUSTACHE_INCLUDE_DIR)
  qflow_missing("kainjow Mustache (kainjow/mustache.hpp)" libkainjow-mustache-dev)
endif()
add_library(qflow_mustache INTERFACE)
target_include_directories(qflow_mustache SYSTEM INTERFACE ${KAINJOW_MUSTACHE_INCLUDE_DIR})

find_package(OpenMP QUIET COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
  qflow_missing("OpenMP for C++" "libgomp1 (with g++)")
endif()

if(QFLOW_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    qflow_missing("GoogleTest" libgtest-dev)
  endif()
endif()
if(QFLOW_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    qflow_missing("Google Benchmark" libbenchmark-dev)
  endif()
endif()

# MPI is optional: without it qflow runs on one rank (ranks/team.h).
set(QFLOW_HAVE_MPI OFF)
if(QFLOW_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(QFLOW_HAVE_MPI ON)
  else()
    message(WARNING "qflow: MPI not found: built for one rank. Install the Debian packages "
                    "'libopenmpi-dev openmpi-bin' (scripts/install-deps.sh) for comparisons over ranks.")
  endif()
endif()

find_program(GNUPLOT_EXECUTABLE gnuplot)
if(NOT GNUPLOT_EXECUTABLE)
  message(WARNING "qflow: gnuplot not found: reports will have no charts. "
                  "Install the Debian package 'gnuplot-nox'.")
endif()

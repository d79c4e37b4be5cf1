include(GoogleTest)

# One test executable per module; physics tests compare with analytic references. Labels:
# unit (fast), physics (validation against references), long (validation runs of minutes).
# ctest -j runs several OpenMP tests at once: passive waiting keeps idle threads from
# spinning on the cores the other tests need.
# COST (optional) orders the tests for ctest -j: the ones of minutes first, so that no core
# idles at the end while the last long test runs alone (ctest's own timings replace it after
# the first run of a build folder).
function(qflow_test name)
  cmake_parse_arguments(T "" "COST" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${T_LABELS}" COST ${T_COST} ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()

# ranks/: shares and the one-rank collectives; with MPI, qflow under mpirun on 2 and 3 ranks
# (oversubscribed, as root in CI) against the single-process runs, bit for bit.
qflow_test(test_ranks
  SOURCES ranks/test_team.cpp
  LIBS qflow_ranks
  LABELS unit)
if(QFLOW_HAVE_MPI)
  qflow_test(test_mpi
    SOURCES ranks/test_compare_over_ranks.cpp ranks/test_ensembles_over_ranks.cpp ranks/test_sph_over_ranks.cpp
    LIBS qflow_compare
    LABELS mpi)
  target_compile_definitions(test_mpi PRIVATE QFLOW_EXECUTABLE="$<TARGET_FILE:qflow>"
                                              QFLOW_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  # The decomposed SPH fluid through its interface, a gtest program itself run on 2 and 3 ranks.
  add_executable(test_fluid_over_ranks ranks/test_fluid_over_ranks.cpp)
  target_link_libraries(test_fluid_over_ranks PRIVATE qflow_particles GTest::gtest)
  foreach(ranks 2 3)
    add_test(NAME FluidOverRanks.OnRanks${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} -n ${ranks} --oversubscribe $<TARGET_FILE:test_fluid_over_ranks>)
    set_tests_properties(FluidOverRanks.OnRanks${ranks} PROPERTIES LABELS mpi ENVIRONMENT
      "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endif()

qflow_test(test_polymer
  SOURCES polymer/test_noise.cpp polymer/test_spring.cpp polymer/test_stepper.cpp
          polymer/test_references.cpp polymer/test_ensemble.cpp
  LIBS qflow_polymer qflow_random123
  LABELS unit)

# Grid methods: the continuum start-up Couette solvers and the exact Oldroyd-B reference;
# Brownian configuration fields and grid CONNFFESSIT.
qflow_test(test_continuum
  SOURCES continuum/test_continuum.cpp
  LIBS qflow_continuum
  LABELS physics)

qflow_test(test_bcf
  SOURCES bcf/test_bcf.cpp
  LIBS qflow_bcf
  LABELS physics)

# The finite-ensemble bias of CONNFFESSIT against BCF in steady Couette flow (about 20 s).
qflow_test(test_finite_ensemble_bias
  SOURCES bcf/test_finite_ensemble_bias.cpp
  LIBS qflow_compare
  LABELS physics)

qflow_test(test_grid_methods
  SOURCES bcf/test_grid_methods.cpp
  LIBS qflow_compare
  LABELS unit)

qflow_test(test_compare
  SOURCES compare/test_scene.cpp compare/test_statistics.cpp compare/test_output.cpp
          compare/test_cli.cpp compare/test_report.cpp compare/test_scene_input.cpp
          compare/test_stability.cpp compare/test_suite.cpp
          compare/test_scheduler.cpp compare/test_thermal_scenes.cpp compare/test_replicas.cpp
          compare/test_green_kubo.cpp compare/test_method_exercise.cpp compare/test_method_time_steps.cpp
          compare/test_variants.cpp compare/test_method_forms.cpp
  LIBS qflow_compare
  LABELS unit)
target_compile_definitions(test_compare PRIVATE QFLOW_EXECUTABLE="$<TARGET_FILE:qflow>")
add_dependencies(test_compare qflow)

qflow_test(test_particles
  SOURCES particles/test_kernel_neighbours.cpp particles/test_fluid.cpp particles/test_newtonian.cpp
          particles/test_sph_method.cpp particles/test_sph_output.cpp particles/test_velocity_spectrum.cpp
  LIBS qflow_particles qflow_compare qflow_random123
  LABELS unit)
target_compile_definitions(test_particles PRIVATE QFLOW_EXECUTABLE="$<TARGET_FILE:qflow>")
add_dependencies(test_particles qflow)

# The seed paper's Figs. 2-7 from a small sph sweep run by `qflow compare` (about half a minute).
qflow_test(test_sph_figures
  SOURCES particles/test_sph_figures.cpp
  LIBS qflow_compare
  LABELS physics)
target_compile_definitions(test_sph_figures PRIVATE QFLOW_EXECUTABLE="$<TARGET_FILE:qflow>")
add_dependencies(test_sph_figures qflow)

# A sph fluid that breaks down (its peculiar velocity past the sound speed) stops as unstable.
qflow_test(test_sph_breakdown
  SOURCES particles/test_sph_breakdown.cpp
  LIBS qflow_compare
  LABELS physics)

# The relative pressure (particles/fluid.h PressureForm): the ideal gas at full background,
# momentum, refusals, and the quiet sheared solvent at the seed paper's parameters.
qflow_test(test_relative_pressure
  SOURCES particles/test_relative_pressure.cpp
  LIBS qflow_particles
  LABELS physics)

# The runaway at gdot = 10 (README.md, "A quiet fluid"): passive dumbbells (sph.dumbbell_stress)
# leave the Newtonian solvent bit for bit; coupled, their stress moves the particles as they
# stretch, while the mean gradient's growth rate stays negative (900 particles, 3 lambda_H).
qflow_test(test_high_weissenberg
  SOURCES particles/test_high_weissenberg.cpp
  LIBS qflow_particles qflow_compare
  LABELS physics)

# Monaghan's artificial stress (particles/fluid/pair_terms.h): the term, momentum, bits at any
# thread count and after a restart, refusals, and the tensile instability it cures.
qflow_test(test_artificial_stress
  SOURCES particles/test_artificial_stress.cpp
  LIBS qflow_particles
  LABELS physics)

# The non-isothermal GENERIC model: energy, momentum, dumbbell number and entropy.
qflow_test(test_thermal
  SOURCES particles/test_thermal.cpp
  LIBS qflow_particles
  LABELS physics)

qflow_test(test_particles_long
  SOURCES particles/test_polymer_shear.cpp particles/test_quiet_fluid_long.cpp particles/test_mechanism_long.cpp
  LIBS qflow_particles qflow_polymer qflow_compare
  LABELS long
  COST 100)
target_compile_definitions(test_particles_long PRIVATE QFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   QFLOW_EXECUTABLE="$<TARGET_FILE:qflow>")
add_dependencies(test_particles_long qflow)

# Acceptance of the thermal model (issue 4): temperature and dumbbell-number modes against the
# linearised Navier–Stokes–Fourier roots, viscous heating, stress-induced migration; FENE
# springs in the fluid against the ensemble method.
qflow_test(test_thermal_acceptance
  SOURCES particles/test_thermal_modes.cpp particles/thermal_reference.cpp
  LIBS qflow_particles
  LABELS physics)

qflow_test(test_fene_sph
  SOURCES particles/test_fene_sph.cpp
  LIBS qflow_particles qflow_polymer
  LABELS physics)

# The SDPD pair noise (particles/thermal_noise.h): generator, keying, covariances, antisymmetry.
qflow_test(test_thermal_noise
  SOURCES particles/test_thermal_noise.cpp
  LIBS qflow_particles qflow_polymer
  LABELS unit)

# Thermal fluctuations in equilibrium: velocity and temperature distributions from the entropy,
# energy and momentum kept with the noise on.
qflow_test(test_thermal_fluctuations
  SOURCES particles/test_thermal_fluctuations.cpp
  LIBS qflow_particles
  LABELS physics)

# Solid walls (particles/walls.h): start-up Couette flow through the fluid particles. The
# Oldroyd-B start-up over realisations runs for minutes: the same file under "long".
qflow_test(test_walls
  SOURCES particles/test_walls.cpp
  LIBS qflow_particles qflow_continuum qflow_compare
  LABELS physics)
qflow_test(test_walls_long
  SOURCES particles/test_walls.cpp
  LIBS qflow_particles qflow_continuum qflow_compare
  LABELS long
  COST 100)
target_compile_definitions(test_walls_long PRIVATE QFLOW_LONG_TESTS)

# The tutorials' pages (tutorials/step-N/README.md): their stated numbers rerun and checked.
qflow_test(test_tutorials
  SOURCES tutorials/test_tutorials.cpp
  LIBS qflow_compare
  LABELS tutorial
  COST 100)
target_compile_definitions(test_tutorials PRIVATE QFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Green-Kubo at rest (compare/green_kubo.h) through the ensemble and sph: G(t) and eta_p against
# the exact Hookean values (about two CPU-minutes).
qflow_test(test_green_kubo_physics
  SOURCES compare/test_green_kubo_physics.cpp
  LIBS qflow_compare
  LABELS physics
  COST 100)

# The error bars' coverage (compare/statistics.h): z-scores of many seeds against exact answers,
# and a too-small estimator that must fail (about two CPU-minutes; QFLOW_COVERAGE_SEEDS=400
# for the README's table).
qflow_test(test_coverage
  SOURCES compare/test_coverage.cpp
  LIBS qflow_compare
  LABELS physics
  COST 60)

# compare/: scenes, the method registry and adapters, the runner, statistics, HDF5 and JSON
# output, the report, and the `qflow` command.
file(GLOB QFLOW_SCENE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.toml)
set(QFLOW_BUILTIN_SCENES_CPP ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp)
add_custom_command(
  OUTPUT ${QFLOW_BUILTIN_SCENES_CPP}
  COMMAND ${CMAKE_COMMAND} -DSCENES_DIR=${PROJECT_SOURCE_DIR}/scenes
          -DOUTPUT=${QFLOW_BUILTIN_SCENES_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedScenes.cmake
  DEPENDS ${QFLOW_SCENE_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedScenes.cmake
  COMMENT "Embedding the built-in scenes")

# The report's page template, its partial and its style sheet travel inside the binary too:
# each file becomes a source defining one std::string_view of compare/report/page_files.h.
set(QFLOW_REPORT_PAGE_SOURCES)
foreach(entry IN ITEMS kPageTemplate:report.mustache kChartLinksTemplate:chart_links.mustache
                       kStyleSheet:report.css)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 file)
  set(input ${CMAKE_CURRENT_SOURCE_DIR}/report/${file})
  set(output ${CMAKE_CURRENT_BINARY_DIR}/report_${name}.cpp)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DNAME=${name}
            -DNAMESPACE=qflow::compare::report -DHEADER=compare/report/page_files.h
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    COMMENT "Embedding compare/report/${file}")
  list(APPEND QFLOW_REPORT_PAGE_SOURCES ${output})
endforeach()

add_library(qflow_compare
  scene.cpp
  scene_schema.cpp
  ${QFLOW_BUILTIN_SCENES_CPP}
  method_registry.cpp
  methods/homogeneous_observables.cpp
  methods/ensemble_method.cpp
  methods/homogeneous_continuum.cpp
  methods/sph_parameters.cpp
  methods/sph_observables.cpp
  methods/sph_particle_statistics.cpp
  methods/sph_velocity_spectrum.cpp
  methods/sph_groups.cpp
  methods/sph_output.cpp
  methods/sph_checkpoint.cpp
  methods/sph_couette.cpp
  methods/sph_method.cpp
  methods/couette_methods.cpp
  statistics.cpp
  green_kubo.cpp
  hdf5.cpp
  summary.cpp
  resources.cpp
  atomic_file.cpp
  runner.cpp
  comparison.cpp
  stability.cpp
  suite.cpp
  scheduler.cpp
  rank_scheduler.cpp
  record_json.cpp
  report.cpp
  report/format.cpp
  report/accuracy.cpp
  report/runs.cpp
  report/conclusions.cpp
  report/charts.cpp
  report/charts_steady_shear.cpp
  report/charts_cost.cpp
  report/charts_couette.cpp
  report/charts_startup.cpp
  report/charts_scatter.cpp
  report/charts_stability.cpp
  report/charts_green_kubo.cpp
  report/charts_mechanism.cpp
  report/gnuplot.cpp
  report/page.cpp
  ${QFLOW_REPORT_PAGE_SOURCES}
)
target_include_directories(qflow_compare PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(qflow_compare PUBLIC qflow_polymer qflow_particles qflow_bcf qflow_continuum
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES} OpenMP::OpenMP_CXX
  PkgConfig::FFTW3)
target_link_libraries(qflow_compare PRIVATE qflow_mustache)

add_executable(qflow main.cpp)
target_link_libraries(qflow PRIVATE qflow_compare CLI11::CLI11)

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

add_library(qflow_compare
  scene.cpp
  scene_schema.cpp
  ${QFLOW_BUILTIN_SCENES_CPP}
  method_registry.cpp
  methods/homogeneous_observables.cpp
  methods/ensemble_method.cpp
  methods/homogeneous_continuum.cpp
  methods/sph_method.cpp
  methods/couette_methods.cpp
  statistics.cpp
  hdf5.cpp
  summary.cpp
  resources.cpp
  runner.cpp
  comparison.cpp
  stability.cpp
  suite.cpp
  scheduler.cpp
  record_json.cpp
  report.cpp
)
target_include_directories(qflow_compare PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(qflow_compare PUBLIC qflow_polymer qflow_particles qflow_bcf qflow_continuum
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES} OpenMP::OpenMP_CXX)

add_executable(qflow main.cpp)
target_link_libraries(qflow PRIVATE qflow_compare CLI11::CLI11)

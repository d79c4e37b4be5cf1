include(GoogleTest)

# One test executable per module; physics tests compare with analytic references.
function(qflow_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

qflow_test(test_polymer
  SOURCES polymer/test_noise.cpp polymer/test_spring.cpp polymer/test_stepper.cpp
          polymer/test_references.cpp polymer/test_ensemble.cpp
  LIBS qflow_polymer qflow_random123
  LABELS unit)

qflow_test(test_compare
  SOURCES compare/test_scene.cpp compare/test_statistics.cpp compare/test_output.cpp
          compare/test_cli.cpp compare/test_report.cpp
  LIBS qflow_compare
  LABELS unit)
target_compile_definitions(test_compare PRIVATE QFLOW_EXECUTABLE="$<TARGET_FILE:qflow>")
add_dependencies(test_compare qflow)

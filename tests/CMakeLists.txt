add_executable(sabench_tests
  test_config.cpp
  test_kinematics.cpp
  test_terms.cpp
  test_modulation.cpp
  test_problem.cpp
  test_solvers.cpp
  test_spray.cpp
  test_deposition.cpp
  test_scenes.cpp
  test_render.cpp
  test_grasp.cpp
)
target_compile_options(sabench_tests PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench_tests PRIVATE sabench_lib GTest::gtest_main)
target_compile_definitions(sabench_tests PRIVATE SABENCH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
include(GoogleTest)
gtest_discover_tests(sabench_tests DISCOVERY_TIMEOUT 60)

# Command-line behaviour is tested through the real binary.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:sabench>)

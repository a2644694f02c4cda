# NLopt (SLSQP backend). Debian ships two configs named NLopt (nlopt, nlopt_cxx); either sets
# NLOPT_LIBRARIES to its target, and both export the C API used here.
find_package(NLopt 2.7 REQUIRED CONFIG)

# The library: everything but main(), so tests and benchmarks link the same code as the CLI.
add_library(sabench_lib STATIC
  util/config.cpp
  util/png.cpp
  util/output_dir.cpp
  robot/scene.cpp
  robot/arm.cpp
  robot/actuation.cpp
  render/offscreen.cpp
  core/frame.cpp
  core/avoid_screen.cpp
  core/problem.cpp
  core/solver.cpp
  core/solver_ipopt.cpp
  core/solver_slsqp.cpp
  core/history.cpp
  core/modulation.cpp
  core/mode.cpp
  spray/spray_task.cpp
  spray/operator_input.cpp
  spray/spray_run.cpp
  spray/wall.cpp
  spray/deposition.cpp
  spray/coverage_metrics.cpp
  spray/coverage_image.cpp
  grasp/grasp_task.cpp
  grasp/grasp_scene.cpp
  grasp/collision_map.cpp
  grasp/operator_model.cpp
  grasp/command_source.cpp
  grasp/grasp_run.cpp
  harness/atomic_file.cpp
  harness/shard.cpp
  harness/sweep_file.cpp
  harness/sweep_plan.cpp
  harness/sweep_dir.cpp
  harness/run_process.cpp
  harness/progress.cpp
  harness/machine_context.cpp
  harness/sweep_results.cpp
  harness/sweep_run.cpp
  harness/merge.cpp
)
# Only the files that report where they were built from get these (others need no rebuild).
set_source_files_properties(harness/machine_context.cpp cli/cmd_reproduce.cpp PROPERTIES COMPILE_DEFINITIONS
  "SABENCH_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";SABENCH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
target_include_directories(sabench_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sabench_lib PRIVATE ${SABENCH_WARNINGS})
target_compile_definitions(sabench_lib PUBLIC SABENCH_SCENE_DIR="${SABENCH_SCENE_DIR}")
target_link_libraries(sabench_lib PUBLIC
  mujoco::mujoco Eigen3::Eigen tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PNG::PNG PkgConfig::IPOPT PkgConfig::OSMESA)
target_link_libraries(sabench_lib PUBLIC ${NLOPT_LIBRARIES})

add_executable(sabench
  cli/main.cpp
  cli/common.cpp
  cli/cmd_render.cpp
  cli/cmd_grasp.cpp
  cli/cmd_spray.cpp
  cli/cmd_sweep.cpp
  cli/cmd_merge.cpp
  cli/cmd_reproduce.cpp
)
target_compile_options(sabench PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench PRIVATE sabench_lib CLI11::CLI11)
# The binary lives at build/sabench, as the README says.
set_target_properties(sabench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

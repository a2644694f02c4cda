# Shared by the microbenchmarks and the ratio check, so both time the same cycle.
add_library(sabench_bench_common STATIC bench_scene.cpp cycle_loop.cpp)
target_compile_options(sabench_bench_common PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench_bench_common PUBLIC sabench_lib)

add_executable(sabench-microbench bench_main.cpp bench_kinematics.cpp bench_terms.cpp bench_cycle.cpp bench_ga.cpp)
target_compile_options(sabench-microbench PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench-microbench PRIVATE sabench_bench_common benchmark::benchmark)
set_target_properties(sabench-microbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The timing ratios CI guards against results/baseline/timing.json (tests/CMakeLists.txt).
add_executable(sabench-ratios ratio_check.cpp)
target_compile_options(sabench-ratios PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench-ratios PRIVATE sabench_bench_common)
set_target_properties(sabench-ratios PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(sabench-microbench bench_core.cpp)
target_compile_options(sabench-microbench PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench-microbench PRIVATE sabench_lib benchmark::benchmark)
set_target_properties(sabench-microbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

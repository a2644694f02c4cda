# The extension claim's test for experiments: the command line linked with one more file, an
# experiment registered there (reach_experiment.cpp), and nothing else changed;
# test_experiment_plugin.sh runs it through the listings, the check gate, a run, a sweep (whose
# runs exec this same binary) and a bad key.
add_executable(sabench_experiment_plugin reach_experiment.cpp)
target_compile_options(sabench_experiment_plugin PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench_experiment_plugin PRIVATE sabench_cli)
add_test(NAME experiment_plugin COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_experiment_plugin.sh
         $<TARGET_FILE:sabench_experiment_plugin>)
set_tests_properties(experiment_plugin PROPERTIES TIMEOUT 300)

# libFuzzer harnesses (-DSABENCH_FUZZ=ON, clang only): the config layer (TOML file + --set, schema) and the
# operator command-log parser, with ASan and UBSan. Seed corpora and dictionaries are here;
# scripts/fuzz runs each harness for a bounded time. docs/reliability.md "Sanitizers, fuzzing and static analysis".
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SABENCH_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(SABENCH_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# toml++ is compiled into this harness (its header-only mode) rather than linked from Debian's
# shared library, so that its parser is instrumented and fuzzed too.
add_executable(fuzz_config fuzz_config.cpp ${PROJECT_SOURCE_DIR}/src/util/config.cpp ${PROJECT_SOURCE_DIR}/src/util/keys.cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(fuzz_config PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(fuzz_config PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(fuzz_config PRIVATE ${SABENCH_FUZZ_FLAGS})
target_link_options(fuzz_config PRIVATE ${SABENCH_FUZZ_FLAGS})

# The parser's own file and the few it links to (OperatorModel, which command_source.cpp refers
# to, and what that needs), all instrumented here. Not the library: building this harness alone is
# then a handful of files (scripts/fuzz in CI). A link error naming a new symbol: add its file.
add_executable(fuzz_command_log fuzz_command_log.cpp
  ${PROJECT_SOURCE_DIR}/src/grasp/command_source.cpp ${PROJECT_SOURCE_DIR}/src/grasp/operator_model.cpp
  ${PROJECT_SOURCE_DIR}/src/grasp/operator_profile.cpp ${PROJECT_SOURCE_DIR}/src/grasp/pilot.cpp
  ${PROJECT_SOURCE_DIR}/src/grasp/grasp_scene.cpp ${PROJECT_SOURCE_DIR}/src/robot/scene.cpp
  ${PROJECT_SOURCE_DIR}/src/util/config.cpp ${PROJECT_SOURCE_DIR}/src/util/keys.cpp
  ${PROJECT_SOURCE_DIR}/src/util/data_dir.cpp ${PROJECT_SOURCE_DIR}/src/harness/run_process.cpp
  ${PROJECT_SOURCE_DIR}/src/util/output_dir.cpp)
target_include_directories(fuzz_command_log PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fuzz_command_log PRIVATE mujoco::mujoco Eigen3::Eigen tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json)
target_compile_options(fuzz_command_log PRIVATE ${SABENCH_FUZZ_FLAGS})
target_link_options(fuzz_command_log PRIVATE ${SABENCH_FUZZ_FLAGS})

# A short run of each in ctest (label "fuzz"): the seeds and a few seconds of new inputs.
foreach(h config command_log)
  add_test(NAME fuzz_${h}
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz --bin $<TARGET_FILE_DIR:fuzz_${h}> --seconds 10 ${h})
  set_tests_properties(fuzz_${h} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()

add_executable(sabench_tests
  test_config.cpp
  test_kinematics.cpp
  test_terms.cpp
  test_modulation.cpp
  test_problem.cpp
  test_solvers.cpp
  test_screen.cpp
  test_spray.cpp
  test_deposition.cpp
  test_scenes.cpp
  test_render.cpp
  test_video.cpp
  test_grasp.cpp
  test_sweep.cpp
  test_reliability.cpp
  test_blending.cpp
  test_hindsight.cpp
  test_activity.cpp
  test_clearance.cpp
  test_operator.cpp
  test_curvature.cpp
  test_hessian.cpp
)
target_compile_options(sabench_tests PRIVATE ${SABENCH_WARNINGS})
target_link_libraries(sabench_tests PRIVATE sabench_lib GTest::gtest_main)
target_compile_definitions(sabench_tests PRIVATE SABENCH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
include(GoogleTest)
gtest_discover_tests(sabench_tests DISCOVERY_TIMEOUT 60)

if(SABENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(plugin)
add_subdirectory(experiment_plugin)

# Command-line behaviour is tested through the real binary.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:sabench>)
# A command log carries its config; a replay runs under it and warns naming a key set otherwise.
add_test(NAME replay COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_replay.sh $<TARGET_FILE:sabench>)
# Random draws are never two arguments of one call (their order would differ between compilers).
add_test(NAME draw_order COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_draw_order.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(replay PROPERTIES TIMEOUT 300)
# Bad input (config, --set, scenes, operator logs, output dirs) and run-time faults (solver
# failures, simulation instability): exit codes, messages, nothing written or lost (docs/reliability.md "Exit codes and error messages").
add_test(NAME bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.sh $<TARGET_FILE:sabench>)
set_tests_properties(bad_input PROPERTIES TIMEOUT 300)
# The reliability battery (issue 16): --out never replaces what sabench did not write, crashes,
# joystick devices, sweep size cap, misleading success, --check and the sweep's check pass,
# signals and messages; each case checks that nothing around the run's own output changed.
add_test(NAME battery COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_battery.sh $<TARGET_FILE:sabench>)
set_tests_properties(battery PROPERTIES TIMEOUT 600)
# Sweeps through the real binary: resume, shards and merge, --jobs, SIGINT/SIGTERM/SIGKILL.
add_test(NAME sweep_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_cli.sh $<TARGET_FILE:sabench>)
set_tests_properties(sweep_cli PROPERTIES TIMEOUT 300)

# Timing ratios (cycle time in kinematics+Jacobian evaluations, screened against full, g_A growth)
# measured in one run against results/baseline/timing.json, with a generous factor: never an
# absolute wall time. Serial, so the other tests do not share its cores.
# The timing-ratio check runs after ctest, alone: scripts/check-timing (called by scripts/test).

# The report's rules for the spraying sections (scripts/figures_spray.py): "not testable here" for a
# setup-variance claim below the timing noise or a mechanism that did not act; matched overlap.
add_test(NAME figures_spray COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_figures_spray.py)
# The report's shared rules (scripts/report_common.py): no verdict with n < 2, --quick verdicts indicative.
add_test(NAME report_common COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_common.py)

# The docs are true to the binary: every config key, option, output file, repository path and
# cross-reference named in README.md and docs/ exists; the checker finds a deliberate error of each
# kind in a copy of the docs (tests/test_docs.py; a small spray, grasp and sweep run for the outputs).
add_test(NAME docs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_docs.py $<TARGET_FILE:sabench>)
set_tests_properties(docs PROPERTIES TIMEOUT 600)

# scripts/make-figures rebuilds the figures from a sweep's summaries and figure_data.json alone (a
# reference-shaped copy), its Fig. 7 section equal to the one made from the runs' files.
add_test(NAME make_figures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_make_figures.sh $<TARGET_FILE:sabench>)
set_tests_properties(make_figures PROPERTIES TIMEOUT 300)

# The field reference docs/fields.md is every field and column a run writes, in order, none twice;
# metrics.json carries its schema version, sabench version and revision (tests/test_fields.py).
add_test(NAME fields COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fields.py $<TARGET_FILE:sabench>)
set_tests_properties(fields PROPERTIES TIMEOUT 600)

# An installed copy (cmake --install into a temporary prefix) runs from elsewhere with its own data.
add_test(NAME install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install PROPERTIES TIMEOUT 120)

# The Python package (python/, docs/python.md), with Debian's interpreter and pytest: small runs
# with their metrics checked, both seats of the environment, a Python arbiter, load(); and every
# Python example of docs/python.md run as it is written.
if(SABENCH_PYTHON)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python_docs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_docs.py
                                    ${PROJECT_SOURCE_DIR}/docs/python.md)
  # The Python arbiter's overhead benchmark, small: it runs and both modes give one trajectory.
  add_test(NAME python_bench COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_arbiter.py
                                     --points 40 --repeats 1)
  set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  if(SABENCH_SANITIZE)
    # Debian's interpreter is not instrumented: the module needs the ASan runtime loaded first, and
    # the interpreter's own allocations that live until exit are not this project's leaks.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(asan_python "LD_PRELOAD=${asan_runtime}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:strict_string_checks=1")
    list(APPEND python_env ${asan_python})
    # The battery's Python cases too (its sabench runs have the runtime linked in: not for those).
    string(REPLACE ";" " " asan_python "${asan_python}")
    set_tests_properties(battery PROPERTIES ENVIRONMENT "SABENCH_TEST_PYTHON_ENV=${asan_python}")
  endif()
  set_tests_properties(python python_docs python_bench PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
endif()

if(SABENCH_SANITIZE)
  # Under ASan and UBSan everything runs 3-5 times slower (scripts/sanitize): the script tests get
  # four times their time.
  foreach(t replay bad_input battery sweep_cli docs make_figures fields)
    get_test_property(${t} TIMEOUT old)
    math(EXPR new "${old} * 4")
    set_tests_properties(${t} PROPERTIES TIMEOUT ${new})
  endforeach()
endif()

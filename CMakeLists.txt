cmake_minimum_required(VERSION 3.24)
project(sabench VERSION 0.1.0 LANGUAGES CXX)

# Headless benchmark harness for shared autonomy (Mower et al., RO-MAN 2019).
# Every dependency is a Debian bookworm package: see scripts/install-deps.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SABENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SABENCH_SANITIZE)
  # No recovery: undefined behaviour fails the test that hit it instead of printing a line.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses in tests/fuzz (clang only); scripts/fuzz builds and runs them.
option(SABENCH_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)

find_package(mujoco REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PNG REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Warnings on, for our code only.
set(SABENCH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# No path of this machine is compiled in (util/data_dir.hpp): __FILE__ is relative to the checkout,
# and a build tree finds its checkout's scenes/, bench/ and scripts/ through this file.
add_compile_options(-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)
file(WRITE ${PROJECT_BINARY_DIR}/sabench-source-dir "${PROJECT_SOURCE_DIR}\n")

# The Python package (python/, docs/python.md): pybind11 and Python's headers from Debian
# (pybind11-dev, python3-dev), with Debian's interpreter, which has numpy and pandas.
option(SABENCH_PYTHON "Build the Python package (python/)" ON)
if(SABENCH_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the package and its tests")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "Python package: ${Python3_EXECUTABLE} ${Python3_VERSION}, pybind11 ${pybind11_VERSION}")
  else()
    message(WARNING "The Python package is skipped: pybind11 (pybind11-dev) or Python's headers (python3-dev) "
                    "were not found; scripts/install-deps installs them (or -DSABENCH_PYTHON=OFF)")
    set(SABENCH_PYTHON OFF)
  endif()
endif()

add_subdirectory(src)
add_subdirectory(bench)
if(SABENCH_PYTHON)
  add_subdirectory(python)
endif()

enable_testing()
add_subdirectory(tests)

# cmake --install build --prefix P: the binaries in P/bin, the data in P/share/sabench (where an
# installed binary looks for it, <exe dir>/../share/sabench; util/data_dir.hpp). The scripts that
# work on results rather than on a checkout come along; build, test, run and the rest do not.
install(TARGETS sabench sabench-microbench sabench-ratios RUNTIME DESTINATION bin)
install(DIRECTORY scenes/ DESTINATION share/sabench/scenes)
# The committed reference, so that an installed `sabench compare FRESH` has its default reference.
install(DIRECTORY results/ DESTINATION share/sabench/results)
file(GLOB SABENCH_SWEEP_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.toml)
install(FILES ${SABENCH_SWEEP_FILES} DESTINATION share/sabench/bench)
install(PROGRAMS scripts/make-figures scripts/plot-bench scripts/spray-timing DESTINATION share/sabench/scripts)
install(FILES scripts/figure_style.py scripts/report_common.py scripts/figures_spray.py scripts/figures_grasp.py
        DESTINATION share/sabench/scripts)
install(PROGRAMS scripts/cluster/slurm-sweep.sbatch scripts/cluster/gnu-parallel-sweep
        DESTINATION share/sabench/scripts/cluster)

# The Python package (docs/python.md): the module _sabench (pybind11, linked to the library) and the
# package's Python files, laid out as build/python/sabench/ so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import sabench"
# works from the build tree; `cmake --install` puts the same package in
# PREFIX/lib/python3/site-packages/sabench. Debian's interpreter (/usr/bin/python3, which has
# Debian's numpy, pandas and pytest) unless Python3_EXECUTABLE says otherwise: a pyenv python3 on
# PATH has none of them.
# The module is a shared library linked to the project's static one, which must then be
# position-independent code (the same arithmetic: results unchanged, the digests say so).
set_target_properties(sabench_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
set(SABENCH_PY_DIR ${PROJECT_BINARY_DIR}/python/sabench)
# NO_EXTRAS: no link-time optimisation of the whole library into the module (minutes of linking).
pybind11_add_module(_sabench MODULE NO_EXTRAS module.cpp convert.cpp arbiter.cpp seat.cpp grasp_env.cpp
                                               spray_env.cpp)
target_link_libraries(_sabench PRIVATE sabench_lib)
target_compile_options(_sabench PRIVATE ${SABENCH_WARNINGS})
set_target_properties(_sabench PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SABENCH_PY_DIR})
file(GLOB SABENCH_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sabench/*.py)
foreach(f ${SABENCH_PY_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${SABENCH_PY_DIR}/${name} COPYONLY)
endforeach()

set(SABENCH_PY_INSTALL lib/python3/site-packages/sabench)
install(TARGETS _sabench LIBRARY DESTINATION ${SABENCH_PY_INSTALL})
install(FILES ${SABENCH_PY_FILES} DESTINATION ${SABENCH_PY_INSTALL})

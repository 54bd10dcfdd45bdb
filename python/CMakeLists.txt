# The Python package `viscache` (a pybind11 extension, `_viscache`, under a small package),
# built into build/python so that `PYTHONPATH=build/python python3 -c "import viscache"`
# works from the repository root.
# Debian's python3-numpy and python3-pytest belong to Debian's interpreter; build for it, and
# test with it, even where another python3 comes first in PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "viscache: no pybind11-dev / python3-dev: the Python module is not built")
    return()
endif()

set(VISCACHE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/viscache)
# NO_EXTRAS: no link-time optimisation of the small module (the library it links has none).
pybind11_add_module(viscache_python NO_EXTRAS viscache_module.cpp)
target_link_libraries(viscache_python PRIVATE viscache_lib)
set_target_properties(viscache_python PROPERTIES OUTPUT_NAME _viscache
    LIBRARY_OUTPUT_DIRECTORY ${VISCACHE_PYTHON_DIR})
configure_file(viscache/__init__.py ${VISCACHE_PYTHON_DIR}/__init__.py COPYONLY)
# For tests/CMakeLists.txt: the interpreter that has numpy and pytest.
set(VISCACHE_PYTHON ${Python3_EXECUTABLE} PARENT_SCOPE)

# The Python module `bispec` (pybind11) on bispec_core: build/python/bispec/ holds the package, so
#   PYTHONPATH=build/python python3 -c "import bispec"
# works from the build tree. Debian's interpreter is the default (its numpy, mpi4py and pytest are the
# packages scripts/install-deps.sh installs); another with -DPython3_EXECUTABLE=...
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(BISPEC_PYTHON_FILES
    bispec/__init__.py
    bispec/_mesh.py
    bispec/_options.py
    bispec/_result.py
    bispec/theory.py
)
bispec_check_listed(${CMAKE_CURRENT_LIST_FILE} ${CMAKE_CURRENT_SOURCE_DIR} "bispec/*.py" ${BISPEC_PYTHON_FILES})
set(BISPEC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/bispec)
foreach(file IN LISTS BISPEC_PYTHON_FILES)
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

pybind11_add_module(bispec_python MODULE src/module.cpp)
target_link_libraries(bispec_python PRIVATE bispec_core)
set_target_properties(bispec_python PROPERTIES OUTPUT_NAME _bispec LIBRARY_OUTPUT_DIRECTORY ${BISPEC_PYTHON_PACKAGE_DIR})
bispec_set_warnings(bispec_python)

# comm= takes an mpi4py communicator through mpi4py's C API (Debian: python3-mpi4py).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import mpi4py; print(mpi4py.get_include())"
                OUTPUT_VARIABLE BISPEC_MPI4PY_INCLUDE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE _bispec_mpi4py_status)
if(_bispec_mpi4py_status EQUAL 0 AND EXISTS ${BISPEC_MPI4PY_INCLUDE}/mpi4py/mpi4py.h)
  target_include_directories(bispec_python PRIVATE ${BISPEC_MPI4PY_INCLUDE})
  target_compile_definitions(bispec_python PRIVATE BISPEC_WITH_MPI4PY)
  message(STATUS "Python module: ${Python3_EXECUTABLE}, with mpi4py (${BISPEC_MPI4PY_INCLUDE})")
else()
  message(STATUS "Python module: ${Python3_EXECUTABLE}, without mpi4py (comm= unavailable)")
endif()

# Installed as PREFIX/lib/pythonX.Y/site-packages/bispec unless told otherwise.
set(BISPEC_INSTALL_PYTHONDIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
    CACHE STRING "Where `cmake --install` puts the Python package, relative to the prefix")
install(TARGETS bispec_python LIBRARY DESTINATION ${BISPEC_INSTALL_PYTHONDIR}/bispec)
list(TRANSFORM BISPEC_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE _bispec_python_paths)
install(FILES ${_bispec_python_paths} DESTINATION ${BISPEC_INSTALL_PYTHONDIR}/bispec)

# pytest (Debian: python3-pytest) with the interpreter the module is built for (label python): against
# the program on the same inputs (some of them start the program and the module on 2 ranks with the
# launcher), and under the MPI launcher on 2 ranks with mpi4py.
if(BISPEC_BUILD_TESTS)
  set(_bispec_pytest ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  set(_bispec_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "BISPEC_EXECUTABLE=$<TARGET_FILE:bispec>"
                         "BISPEC_CACHE_DIR=${PROJECT_BINARY_DIR}/python/test-cache"
                         "BISPEC_MPI_LAUNCHER=${BISPEC_MPI_LAUNCHER}")
  add_test(NAME python_tests
           COMMAND ${_bispec_pytest} --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS python PROCESSORS 2 TIMEOUT 300
                       ENVIRONMENT "${_bispec_python_env};${BISPEC_MPI_TEST_ENVIRONMENT}")
  add_test(NAME python_mpi_np2
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${BISPEC_MPIEXEC_PREFLAGS} ${Python3_EXECUTABLE}
                   ${MPIEXEC_POSTFLAGS} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi)
  set_tests_properties(python_mpi_np2 PROPERTIES LABELS "python;mpi" PROCESSORS 2 TIMEOUT 300
                       ENVIRONMENT "${_bispec_python_env};${BISPEC_MPI_TEST_ENVIRONMENT}")
endif()

# The example end to end at a small size: it must write its figure.
if(BISPEC_BUILD_TESTS)
  add_test(NAME python_example
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/measure_from_python.py
                   --out ${PROJECT_BINARY_DIR}/python/example --particles 48 --box 800 --bispec $<TARGET_FILE:bispec>)
  set_tests_properties(python_example PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${_bispec_python_env}"
                       PASS_REGULAR_EXPRESSION "wrote [^\n]*measure_from_python.png")
endif()

# The `proxima` Python package: the _proxima extension (pybind11) beside the
# pure-Python modules, laid out in ${CMAKE_BINARY_DIR}/python/proxima so that
# PYTHONPATH=${CMAKE_BINARY_DIR}/python imports it from the build tree.
#
# Debian's interpreter is the one that has python3-numpy and the rest; a
# python3 earlier on PATH (pyenv, a virtualenv) may not. -DPython_EXECUTABLE
# chooses another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PROXIMA_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(PROXIMA_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
set(package_dir ${PROXIMA_PYTHON_DIR}/proxima)

pybind11_add_module(_proxima MODULE NO_EXTRAS
  src/module.cc
  src/logs.cc
  src/estimator_options.cc
  src/estimate.cc
  src/real_time.cc
  src/nmpc.cc
  src/flights.cc
  src/calibration.cc)
target_link_libraries(_proxima PRIVATE proxima::offline proxima::closed_loop)
target_compile_options(_proxima PRIVATE ${PROXIMA_WARNINGS})
# Glue: the work runs in the libraries at the build's optimisation.
target_compile_options(_proxima PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
set_target_properties(_proxima PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

set(python_sources __init__.py __init__.pyi _options.py _results.py dask.py experiment.py
    py.typed)
foreach(file ${python_sources})
  configure_file(proxima/${file} ${package_dir}/${file} COPYONLY)
endforeach()

# Where `cmake --install` puts the package: the interpreter's own
# site-packages under the install prefix (on Debian, /usr/local ->
# /usr/local/lib/python3.X/dist-packages), else lib/python3.X/site-packages.
if(NOT DEFINED PROXIMA_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import site,sys; p=[d for d in site.getsitepackages() if d.startswith(sys.argv[1].rstrip('/')+'/')]; print(p[0][len(sys.argv[1].rstrip('/'))+1:] if p else 'lib/python%d.%d/site-packages' % sys.version_info[:2])"
      ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE python_install_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(PROXIMA_PYTHON_INSTALL_DIR ${python_install_dir} CACHE STRING
      "Where the proxima Python package is installed, relative to the prefix")
endif()
install(TARGETS _proxima LIBRARY DESTINATION ${PROXIMA_PYTHON_INSTALL_DIR}/proxima)
list(TRANSFORM python_sources PREPEND proxima/)
install(FILES ${python_sources} DESTINATION ${PROXIMA_PYTHON_INSTALL_DIR}/proxima)

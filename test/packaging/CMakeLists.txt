# Installs the build tree into a scratch prefix and builds a tiny consumer
# against it with find_package(proxima).
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/install)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME packaging.install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${prefix})
add_test(NAME packaging.consumer_configure
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer -B ${consumer_build}
          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
          -DPROXIMA_ULOG=${PROJECT_SOURCE_DIR}/test/data/px4_ulog/sample_px4_events.ulg)
add_test(NAME packaging.consumer_build
  COMMAND ${CMAKE_COMMAND} --build ${consumer_build})
add_test(NAME packaging.consumer_run COMMAND ${consumer_build}/proxima_consumer)
set_tests_properties(packaging.install PROPERTIES FIXTURES_SETUP proxima_installed)
set_tests_properties(packaging.consumer_configure PROPERTIES
  FIXTURES_REQUIRED proxima_installed FIXTURES_SETUP consumer_configured)
set_tests_properties(packaging.consumer_build PROPERTIES
  FIXTURES_REQUIRED consumer_configured FIXTURES_SETUP consumer_built)
set_tests_properties(packaging.consumer_run PROPERTIES
  FIXTURES_REQUIRED consumer_built PASS_REGULAR_EXPRESSION "hover thrust 13.7.*MHE force z 0.5.*NMPC thrust 13.7.*calibrated T_max 33.9. N .converged.*ULog estimate: [1-9][0-9]* steps, 0 solver failures.*PID . MHE flight: 299 rows, 299 estimator updates")
set_tests_properties(packaging.install packaging.consumer_configure packaging.consumer_build
                     packaging.consumer_run PROPERTIES LABELS packaging)

# A consumer of the estimator's public header needs Eigen, not Ceres.
get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(header_path ${prefix}/${CMAKE_INSTALL_INCLUDEDIR} ${eigen_includes})
list(JOIN header_path "|" header_path)
add_test(NAME packaging.mhe_header_without_ceres
  COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DINCLUDE_DIRS=${header_path}"
          -DHEADER=proxima/estimation/moving_horizon_estimator.h -DFORBIDDEN=ceres
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/header-check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_header_dependencies.cmake)
set_tests_properties(packaging.mhe_header_without_ceres PROPERTIES
  FIXTURES_REQUIRED proxima_installed LABELS packaging)

# The Python package as `cmake --install` lays it out: importable from the
# prefix's site-packages, alone (not the build tree's copy), and working.
if(PROXIMA_BUILD_PYTHON)
  add_test(NAME packaging.python_import
    COMMAND ${PROXIMA_PYTHON_EXECUTABLE} -c
      "import sys, proxima; assert proxima.__file__.startswith(sys.argv[1]), proxima.__file__; r = proxima.estimate(sys.argv[2], mass=1.5, tune=False); print('installed', proxima.__file__, r.summary.steps, 'steps')"
      ${prefix} ${PROJECT_SOURCE_DIR}/test/data/px4_ulog/sample.ulg)
  set_tests_properties(packaging.python_import PROPERTIES
    ENVIRONMENT "PYTHONPATH=${prefix}/${PROXIMA_PYTHON_INSTALL_DIR}"
    FIXTURES_REQUIRED proxima_installed LABELS packaging
    PASS_REGULAR_EXPRESSION "installed .*/proxima/__init__.py [1-9][0-9]* steps")
endif()

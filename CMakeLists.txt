cmake_minimum_required(VERSION 3.18)
project(proxima VERSION 0.1.0 DESCRIPTION
  "Force estimation and NMPC for multirotors close to surfaces" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(PROXIMA_BUILD_TESTS "Build the test suites" ON)
option(PROXIMA_BUILD_APPS "Build the proxima command line" ON)
option(PROXIMA_BUILD_PYTHON "Build the proxima Python package (with the apps)" ON)
option(PROXIMA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PROXIMA_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(PROXIMA_FUZZ "Build the libFuzzer targets of the log readers (Clang)" OFF)

if(PROXIMA_SANITIZE)
  # Any UB is a failure, not a message; frame pointers for readable stacks.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PROXIMA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PROXIMA_FUZZ needs Clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/ProximaLibrary.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)

add_subdirectory(models)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(datasets)
add_subdirectory(calibration)
if(PROXIMA_BUILD_APPS)
  add_subdirectory(apps)
endif()

install(EXPORT proximaTargets NAMESPACE proxima::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/proxima)
configure_package_config_file(cmake/proximaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/proximaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/proxima)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/proximaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/proximaConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/proximaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/proxima)

if(PROXIMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# proxima_add_library(<folder> SOURCES ... [DEPENDS ...] [NO_PRECOMPILED_HEADERS])
#
# Creates the target proxima_<folder> with the alias proxima::<folder>, public
# headers under <folder>/include, and installs and exports both.
set(PROXIMA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# Eigen, Ceres' Jet and the standard headers most units include take 1.5 to
# 2 s to parse in every unit: compiled once for the libraries (proxima_models
# builds it, the others reuse it) and once for the tests (test/).
option(PROXIMA_PRECOMPILE_HEADERS "Precompile the common headers once per layer" ON)
set(PROXIMA_COMMON_HEADERS <algorithm> <cmath> <functional> <memory> <stdexcept> <string>
    <vector> <Eigen/Dense> <ceres/jet.h>)

function(proxima_add_library folder)
  cmake_parse_arguments(ARG "NO_PRECOMPILED_HEADERS" "" "SOURCES;DEPENDS" ${ARGN})
  set(target proxima_${folder})
  add_library(${target} ${ARG_SOURCES})
  add_library(proxima::${folder} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder}
                                             POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS})
  target_compile_options(${target} PRIVATE ${PROXIMA_WARNINGS})
  if(PROXIMA_PRECOMPILE_HEADERS AND NOT ARG_NO_PRECOMPILED_HEADERS)
    if(target STREQUAL proxima_models)
      target_precompile_headers(${target} PRIVATE ${PROXIMA_COMMON_HEADERS})
    else()
      target_precompile_headers(${target} REUSE_FROM proxima_models)
    endif()
  endif()
  install(TARGETS ${target} EXPORT proximaTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

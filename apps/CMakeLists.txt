add_subdirectory(closed_loop)
add_subdirectory(offline)
add_subdirectory(cli)
# Not under the sanitizers: an instrumented extension loads only into an
# interpreter started with the sanitizer's runtime preloaded.
if(PROXIMA_BUILD_PYTHON AND NOT PROXIMA_SANITIZE)
  add_subdirectory(python)
endif()

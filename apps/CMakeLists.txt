add_subdirectory(closed_loop)
add_subdirectory(offline)
add_subdirectory(cli)

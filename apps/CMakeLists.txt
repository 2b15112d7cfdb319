add_subdirectory(closed_loop)
add_subdirectory(cli)

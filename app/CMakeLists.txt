add_subdirectory(cli)
add_subdirectory(plot)
add_subdirectory(console)
add_subdirectory(armsim)

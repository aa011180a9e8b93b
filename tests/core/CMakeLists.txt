add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(sim)

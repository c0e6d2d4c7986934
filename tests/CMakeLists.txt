add_subdirectory(common)
add_subdirectory(allocator)
add_subdirectory(sim)
add_subdirectory(tools)

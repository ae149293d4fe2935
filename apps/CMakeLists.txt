add_subdirectory(rockdem)
add_subdirectory(verify)

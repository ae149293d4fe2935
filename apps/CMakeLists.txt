add_subdirectory(rockdem)

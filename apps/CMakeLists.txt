add_subdirectory(rockdem)
add_subdirectory(verify)
add_subdirectory(calibrate)

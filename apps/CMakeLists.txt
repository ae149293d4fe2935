add_subdirectory(rockdem)
add_subdirectory(verify)
add_subdirectory(calibrate)
add_subdirectory(make_dataset)

add_executable(rockdem main.cpp commands.cpp)
target_link_libraries(rockdem PRIVATE dem_io coupling CLI11::CLI11)
target_compile_definitions(rockdem PRIVATE ROCKDEM_VERSION="${PROJECT_VERSION}")

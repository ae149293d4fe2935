add_executable(verify main.cpp)
target_link_libraries(verify PRIVATE verification dem_io CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(make-dataset main.cpp)
target_link_libraries(make-dataset PRIVATE calibration dem_io CLI11::CLI11 nlohmann_json::nlohmann_json)

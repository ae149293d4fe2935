add_executable(calibrate main.cpp)
target_link_libraries(calibrate PRIVATE calibration dem_io CLI11::CLI11 MPI::MPI_CXX)

add_executable(verify main.cpp suite.cpp report.cpp cases_lattice.cpp cases_micromechanics.cpp cases_continuum.cpp
  cases_liao.cpp cases_confined.cpp cases_size.cpp)
target_link_libraries(verify PRIVATE calibration verification coupling dem_io CLI11::CLI11 nlohmann_json::nlohmann_json)

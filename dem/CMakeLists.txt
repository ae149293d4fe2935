# One file per effect of the catalogue (dem/effects.hpp); a new one needs no line here.
file(GLOB effect_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/effects/*.cpp)

# The bonded-sphere engine. Depends on Eigen and OpenMP only (no deal.II in the hot path).
add_library(dem
  src/bonded_specimen.cpp
  src/contact_list.cpp
  src/effects.cpp
  ${effect_sources}
  src/contact_kernel.cpp
  src/measurement.cpp
  src/neighbor_search.cpp
  src/packing.cpp
  src/simulation.cpp
  src/simulation_state.cpp
  src/laboratory_test.cpp
  src/lateral_boundary.cpp
  src/membrane.cpp
  src/platens.cpp
  src/servo_wall.cpp
  src/test_protocol.cpp
  src/axial_loading.cpp
  src/wall.cpp
  src/work_split.cpp
)
target_include_directories(dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX rockdem_flags)

# Input (YAML/JSON) and output (VTK XML, CSV): kept out of the engine target so the engine builds
# against Eigen alone.
add_library(dem_io
  src/input.cpp
  src/output.cpp
  src/run_checkpoint.cpp
  src/run_summary.cpp
)
target_link_libraries(dem_io PUBLIC dem yaml-cpp nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

# The intact-bond kernel vectorises only if sqrt may not set errno (nothing here reads errno).
set_source_files_properties(src/contact_kernel.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# DEM <-> FEM platen interface: sphere-surface contact through dem's plane walls, consistent nodal
# forces, and the surface compliance of the deal.II platen.
add_library(coupling src/fem_platen.cpp)
target_include_directories(coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coupling PUBLIC dem fem)

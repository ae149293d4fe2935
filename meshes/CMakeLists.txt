# The generator of the stored platen meshes (see README.md).
add_executable(make_platen_mesh make_platen_mesh.cpp)
target_link_libraries(make_platen_mesh PRIVATE fem)

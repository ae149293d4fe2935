# deal.II linear elasticity: the platen bodies and the continuum reference solutions.
add_library(fem
  src/elastic_body.cpp
  src/cylinder_mesh.cpp
  src/axisymmetric_cylinder.cpp
)
deal_ii_setup_target(fem)
# deal.II's flags (-std=c++17 -O2 ...) stay on this target: the C++20 engine and programs that link
# fem keep their own. They get deal.II's headers and libraries through fem.
set_property(TARGET fem PROPERTY INTERFACE_COMPILE_OPTIONS "")
target_include_directories(fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(fem SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(fem rockdem_flags)

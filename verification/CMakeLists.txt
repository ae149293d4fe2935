# Reference formulas and cases of the verification suites: closed forms (header-only), the FCC
# lattice case on the DEM engine, and continuum FEM references of the specimen (deal.II, fem/).
add_library(verification
  src/fcc_lattice_case.cpp
  src/continuum_cases.cpp
  src/micromechanics.cpp
  src/strain_measures.cpp
  src/elastic_probe.cpp
  src/liao_fit.cpp
  src/svg_plot.cpp
  src/two_sphere_case.cpp
)
target_include_directories(verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(verification PUBLIC dem fem)

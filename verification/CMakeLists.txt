# Reference formulas for the verification suites (closed forms; FEM references come later).
add_library(verification INTERFACE)
target_include_directories(verification INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# rockdem: bonded-sphere DEM of rock (Wang & Tonon 2009) with deformable FEM platens and a
# verification harness. One CMake project: deal.II, VTK and Eigen link together here.
cmake_minimum_required(VERSION 3.25)

# deal.II must be found, and its cached compiler variables set, before project() (deal.II's rule).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
deal_ii_initialize_cached_variables()

project(rockdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ROCKDEM_NATIVE "Tune for the build machine's CPU (-march=native)" ON)
option(ROCKDEM_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

# deal.II empties CMAKE_CXX_FLAGS_<CONFIG>; the project states its own optimisation flags.
add_library(rockdem_flags INTERFACE)
target_compile_options(rockdem_flags INTERFACE
  -Wall -Wextra
  $<$<CONFIG:Release>:-O3 -DNDEBUG>
  $<$<CONFIG:RelWithDebInfo>:-O2 -g -DNDEBUG>
  $<$<CONFIG:Debug>:-O0 -g>)
if(ROCKDEM_NATIVE)
  target_compile_options(rockdem_flags INTERFACE -march=native)
endif()
if(ROCKDEM_SANITIZE)
  target_compile_options(rockdem_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(rockdem_flags INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(GTest REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)

enable_testing()

add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(meshes)
add_subdirectory(verification)
add_subdirectory(calibration)
add_subdirectory(apps)
add_subdirectory(tests)

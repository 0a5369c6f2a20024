cmake_minimum_required(VERSION 3.16)

# deal.II must be found before project() so that it can set the compiler.
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(fem_dem_contact LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(FDC_NATIVE "Build with -march=native (benchmarks on this machine only; not for CI)" OFF)
option(FDC_SANITIZE "Build the DEM core and unit tests with address/undefined sanitizers" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

set(FDC_WARNINGS -Wall -Wextra -Wno-unused-parameter)
# deal_ii_initialize_cached_variables() empties CMAKE_CXX_FLAGS_RELEASE; targets
# that deal_ii_setup_target() does not touch (dem/, tests, benchmarks) would build
# at -O0 without this.
add_compile_options($<$<CONFIG:Release>:-O3> $<$<CONFIG:Release>:-DNDEBUG>)

# --- the DEM core: no deal.II headers, builds in seconds -----------------------
add_subdirectory(dem)
# --- snapshots (HDF5, no deal.II) ----------------------------------------------
add_subdirectory(io)
# --- FEM bulk (deal.II) --------------------------------------------------------
add_subdirectory(fem)
add_subdirectory(coupling)
# --- deal.II modules and apps ---------------------------------------------------
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)

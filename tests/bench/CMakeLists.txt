# Throughput benchmark of the DEM core (prints a figure; never a test).
add_executable(bench_dem_lattice bench_dem_lattice.cc)
target_link_libraries(bench_dem_lattice PRIVATE dem)
target_include_directories(bench_dem_lattice PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/unit)
# the same benchmark on dem_noclones (no vector clones), for dem_clones_bit_identical
add_executable(bench_dem_lattice_noclones bench_dem_lattice.cc)
target_link_libraries(bench_dem_lattice_noclones PRIVATE dem_noclones)
target_include_directories(bench_dem_lattice_noclones PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/unit)
add_executable(bench_dem_interface bench_dem_interface.cc)
target_link_libraries(bench_dem_interface PRIVATE dem)
target_include_directories(bench_dem_interface PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/unit)
# FEM bulk block (deal.II): serial and under mpirun.
add_executable(bench_fem_block bench_fem_block.cc)
target_link_libraries(bench_fem_block fem)
target_include_directories(bench_fem_block PRIVATE ${CMAKE_SOURCE_DIR})
deal_ii_setup_target(bench_fem_block)

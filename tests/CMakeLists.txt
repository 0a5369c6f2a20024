# Unit tests of the DEM core (no deal.II): GoogleTest, registered with ctest.
add_executable(dem_unit_tests
  unit/test_lattice_hooke.cc
  unit/test_large_strain.cc)
target_link_libraries(dem_unit_tests PRIVATE dem GTest::gtest_main)
target_include_directories(dem_unit_tests PRIVATE ${CMAKE_SOURCE_DIR})
include(GoogleTest)
gtest_discover_tests(dem_unit_tests DISCOVERY_TIMEOUT 60)

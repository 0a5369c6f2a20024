# fem_material: the J2 material point (no deal.II, unit-tested quickly).
add_library(fem_material STATIC j2.cc)
target_link_libraries(fem_material PUBLIC dem)
target_compile_options(fem_material PRIVATE ${FDC_WARNINGS})

# fem: the deal.II bulk block and the FE specimen. deal_ii_setup_target() uses the
# keyword-less target_link_libraries() signature: keep every call on it so.
add_library(fem STATIC block.cc specimen_fe.cc)
target_link_libraries(fem fem_material)
target_compile_options(fem PRIVATE ${FDC_WARNINGS})
deal_ii_setup_target(fem)

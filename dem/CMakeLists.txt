add_library(dem STATIC
  state.cc packing.cc system.cc interaction.cc fragments.cc specimen.cc press_shear.cc surface.cc slide_scene.cc slide.cc stages.cc io_util.cc contact_search.cc system_checkpoint.cc)
target_include_directories(dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(dem PRIVATE ${FDC_WARNINGS})
# sqrt may then compile to the instruction alone (no errno branch), which lets the pair
# loops vectorize; nothing in dem/ reads errno
target_compile_options(dem PRIVATE -fno-math-errno)
# AVX-512F has fused multiply-adds: without contraction every clone of a vectorized
# loop (system.cc, DEM_VECTOR_CLONES) rounds as the plain x86-64 code does
target_compile_options(dem PRIVATE -ffp-contract=off)
if(FDC_NATIVE)
  target_compile_options(dem PUBLIC -march=native)
endif()
if(FDC_SANITIZE)
  target_compile_options(dem PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(dem PUBLIC -fsanitize=address,undefined)
endif()

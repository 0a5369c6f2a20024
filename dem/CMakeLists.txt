set(DEM_SOURCES
  state.cc packing.cc system.cc interaction.cc fragments.cc specimen.cc press_shear.cc surface.cc slide_scene.cc slide.cc stages.cc io_util.cc contact_search.cc system_checkpoint.cc pass_schedule.cc)

# One DEM library target with the project's flags
function(dem_library name)
  add_library(${name} STATIC ${DEM_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_options(${name} PRIVATE ${FDC_WARNINGS})
  # sqrt may then compile to the instruction alone (no errno branch), which lets the
  # pair loops vectorize; nothing in dem/ reads errno
  target_compile_options(${name} PRIVATE -fno-math-errno)
  # AVX-512F has fused multiply-adds: without contraction every clone of a vectorized
  # loop (system.cc, DEM_VECTOR_CLONES) rounds as the plain x86-64 code does
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  if(FDC_SANITIZE)
    target_compile_options(${name} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${name} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

dem_library(dem)
if(FDC_NATIVE)
  target_compile_options(dem PUBLIC -march=native)
endif()

# The same library without the AVX-512/AVX2 clones of the vectorized loops (plain x86-64
# code only), for the ctest dem_clones_bit_identical: the clones must give its results
# bit for bit (tests/scene/clones_identical.sh)
dem_library(dem_noclones)
target_compile_definitions(dem_noclones PRIVATE DEM_NO_CLONES)

# Apps: the shared parameter/command-line layer (app_common, deal.II
# ParameterHandler) and one executable per app in ${CMAKE_BINARY_DIR}/apps.
#
# Note: deal_ii_setup_target() calls target_link_libraries() with the plain
# (keyword-less) signature, so every target_link_libraries() on these targets
# must be keyword-less too (CMake refuses to mix the two signatures).

file(GLOB APP_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cc)
add_library(app_common STATIC ${APP_COMMON_SOURCES})
# dem provides the project root as its PUBLIC include directory, so that
# "dem/parameters.h" and "apps/common/cli.h" both resolve.
target_include_directories(app_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(app_common dem fem_material)
target_compile_options(app_common PRIVATE ${FDC_WARNINGS})
deal_ii_setup_target(app_common)

# fdc_add_app(NAME source.cc...): an app executable linked to app_common (and so
# to dem and deal.II), written to ${CMAKE_BINARY_DIR}/apps.
function(fdc_add_app name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} app_common)
  target_compile_options(${name} PRIVATE ${FDC_WARNINGS})
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
  deal_ii_setup_target(${name})
endfunction()

fdc_add_app(specimen_test specimen_test.cc)
target_link_libraries(specimen_test fem)

fdc_add_app(coupled_slide coupled_slide.cc)
target_link_libraries(coupled_slide fdc_output coupling)
target_compile_definitions(coupled_slide PRIVATE FDC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

fdc_add_app(wave_test wave_test.cc)
target_link_libraries(wave_test coupling)

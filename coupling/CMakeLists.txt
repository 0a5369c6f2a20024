# coupling: the handshake zone (issue 6). weights.h is header-only and deal.II-free;
# fe_points uses deal.II (RemotePointEvaluation). Keyword-less target_link_libraries
# (deal_ii_setup_target uses that signature).
add_library(coupling STATIC coupled_slide.cc fe_points.cc handshake.cc wave_case.cc)
target_link_libraries(coupling fem dem Eigen3::Eigen)
target_compile_options(coupling PRIVATE ${FDC_WARNINGS})
deal_ii_setup_target(coupling)

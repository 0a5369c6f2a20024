# Unit tests of the DEM core (no deal.II): GoogleTest, registered with ctest.
add_executable(dem_unit_tests
  unit/test_lattice_hooke.cc
  unit/test_large_strain.cc
  unit/test_fabric.cc
  unit/test_stages.cc
  unit/test_tension.cc
  unit/test_wave_speed.cc
  unit/test_energy.cc
  unit/test_stability.cc
  unit/test_contact_search.cc
  unit/test_boundary_groups.cc
  unit/test_bonds.cc
  unit/test_fracture.cc
  unit/test_slide.cc
  unit/test_restart.cc
  unit/test_weighted_lattice.cc
  unit/test_metric_cache.cc
  unit/test_correction_pass.cc
  unit/test_pass_schedule.cc)
target_link_libraries(dem_unit_tests PRIVATE dem GTest::gtest_main)
target_include_directories(dem_unit_tests PRIVATE ${CMAKE_SOURCE_DIR})
include(GoogleTest)
gtest_discover_tests(dem_unit_tests DISCOVERY_TIMEOUT 60)

# Overlap weights of the coupling (no deal.II)
add_executable(coupling_unit_tests coupling/test_weights.cc)
target_link_libraries(coupling_unit_tests PRIVATE GTest::gtest_main)
target_include_directories(coupling_unit_tests PRIVATE ${CMAKE_SOURCE_DIR})
gtest_discover_tests(coupling_unit_tests DISCOVERY_TIMEOUT 60)

# Snapshots (HDF5, no deal.II)
add_executable(output_tests unit/test_snapshot.cc)
target_link_libraries(output_tests PRIVATE fdc_output GTest::gtest_main)
target_include_directories(output_tests PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/unit)
gtest_discover_tests(output_tests DISCOVERY_TIMEOUT 60)

# Scene tests: the apps on small parameter files (ctest).
set(SCENE ${CMAKE_CURRENT_SOURCE_DIR}/scene)
# fdc_app_check(NAME APP OUT PRM [ARGS ...] [FILES ...] [JSON ...] [OUTPUT regex]
#               [FAILS_WITH regex] [KEEPS_OUTPUT])
# Runs APP ARGS --set Output/Directory=OUT PRM through scene/run_app_check.cmake (OUT
# relative to this build directory unless absolute): FILES must be in OUT, each JSON
# regex must match OUT/summary.json, OUTPUT must match the standard output;
# FAILS_WITH: the run must fail, its error output match the regex and (unless
# KEEPS_OUTPUT) OUT not exist.
function(fdc_app_check name app out prm)
  cmake_parse_arguments(PARSE_ARGV 4 A "KEEPS_OUTPUT" "OUTPUT;FAILS_WITH" "ARGS;FILES;JSON")
  if(A_KEYWORDS_MISSING_VALUES)
    # (before CMake 3.31 an empty FAILS_WITH "" would silently expect success)
    message(FATAL_ERROR "fdc_app_check(${name}): no value for ${A_KEYWORDS_MISSING_VALUES}")
  endif()
  if(IS_ABSOLUTE "${out}")
    set(dir "${out}")
  else()
    set(dir "${CMAKE_CURRENT_BINARY_DIR}/${out}")
  endif()
  # each -D value one argument: its list separators escaped
  set(args ${A_ARGS} --set "Output/Directory=${dir}" "${prm}")
  foreach(v app args A_FILES A_JSON)
    string(REPLACE ";" "\\;" ${v} "${${v}}")
  endforeach()
  set(defs "-DAPP=${app}" "-DOUTDIR=${dir}" "-DARGS=${args}")
  if(A_FILES)
    list(APPEND defs "-DEXPECT_FILES=${A_FILES}")
  endif()
  if(A_JSON)
    list(APPEND defs "-DEXPECT_JSON=${A_JSON}")
  endif()
  if(DEFINED A_OUTPUT)
    list(APPEND defs "-DEXPECT_OUTPUT=${A_OUTPUT}")
  endif()
  if(DEFINED A_FAILS_WITH)
    list(APPEND defs -DEXPECT_FAIL=ON "-DEXPECT_MSG=${A_FAILS_WITH}")
  endif()
  if(A_KEEPS_OUTPUT)
    list(APPEND defs -DKEEPS_OUTPUT=ON)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/scene/run_app_check.cmake)
endfunction()
set(SPEC $<TARGET_FILE:specimen_test>)
fdc_app_check(specimen_test_small_run ${SPEC} out_small ${CMAKE_SOURCE_DIR}/parameters/specimen_tension.prm
  ARGS --set "Specimen/Width elements=12"
    --set "Specimen/Height rows=24"
    --set "Specimen/Final strain=0.01"
  FILES stress_strain.csv summary.json)
function(fdc_bad_input name prm msg)
  fdc_app_check(bad_input_${name} ${SPEC} out_bad_${name} ${prm} FAILS_WITH "${msg}")
endfunction()
fdc_bad_input(malformed ${SCENE}/bad/malformed.prm "Line <3> of file")
fdc_bad_input(unknown ${SCENE}/bad/unknown.prm "Densityy")
fdc_bad_input(negative_modulus ${SCENE}/bad/negative_modulus.prm "Youngs modulus")
fdc_bad_input(poisson ${SCENE}/bad/poisson.prm "Poisson ratio")
fdc_bad_input(weld_pressures ${SCENE}/bad/weld_pressures.prm "Cold welding/Pressure 1")
fdc_bad_input(fracture_strain ${SCENE}/bad/fracture_strain.prm "Fracture strain")

# Issue 3: tension to failure and press and shear, small and fast
fdc_app_check(specimen_test_failure_small ${SPEC} out_failure ${CMAKE_SOURCE_DIR}/parameters/specimen_failure.prm
  ARGS --set "Specimen/Width elements=10"
    --set "Specimen/Height rows=24"
    --set "Fracture/Work to fracture=30e6"
  FILES stress_strain.csv summary.json
  JSON "\"failed\": true"
    "\"failure_strain\": 0\\."
    "\"ultimate_stress_Pa\": [1-9]"
    "\"plastic_work_at_fracture_J_per_m3\": 3[0-9]+"
    "\"pieces\": 2")
fdc_app_check(specimen_test_press_shear_small ${SPEC} out_press_shear ${CMAKE_SOURCE_DIR}/parameters/press_shear.prm
  ARGS --set "Press and shear/Width elements=8"
    --set "Press and shear/Block rows=4"
  FILES press_shear.csv summary.json
  JSON "\"welded_fraction\": 0\\.[1-9]|\"welded_fraction\": 1"
    "\"welded_pairs\": [0-9]"
    "\"friction_coefficient\": 1")
fdc_app_check(dt_above_bound_refused ${SPEC} out_bad_dt ${CMAKE_SOURCE_DIR}/parameters/specimen_tension.prm
  ARGS --set "DEM/Time step=1e-9"
  FAILS_WITH "stability bound")

# Issue 4: coupled_slide on a small scene; bad input
find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec REQUIRED)
set(SLIDE $<TARGET_FILE:coupled_slide>)
set(SLIDE_SMALL "--set;Model/Model=pure DEM;--set;Scene/Length=60e-6;--set;Scene/Height=50e-6;--set;Run/Sliding distance=1e-6;--set;Output/Output interval=0.1e-6;--set;Output/Snapshots=0,1e-6")
fdc_app_check(coupled_slide_small_run ${SLIDE} out_slide ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  ARGS ${SLIDE_SMALL}
  FILES timeseries.csv fragments.csv summary.json snapshots.xdmf snapshot_0000.h5 snapshot_0001.h5 cof.png zone_0001.png
  JSON "\"lower_sm_m\": [0-9]"
    "\"mean_cof_first_third\""
    "\"stages\": \"[I, ]+"
    "\"mean_cof_stage_II\""
    "\"fragments\""
    "\"energy_balance_error\""
    "\"damping_share_of_work\": 0,"
    "\"friction_coefficient\": 0.3")
add_test(NAME coupled_slide_deterministic
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} "-DARGS=${SLIDE_SMALL};--set;Output/Picture=false"
    -DPRM=${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out_slide_det
    -DFILE=timeseries.csv -P ${SCENE}/deterministic_app.cmake)
function(fdc_bad_slide name msg)
  fdc_app_check(bad_slide_${name} ${SLIDE} out_bad_slide_${name} ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
    ARGS ${ARGN} FAILS_WITH "${msg}")
endfunction()
fdc_bad_slide(rmax "Scene/Asperity height" "--set;Scene/Asperity height=80e-6")
fdc_bad_slide(rmax_pure_dem "Scene/Asperity height" "--set;Model/Model=pure DEM;--set;Scene/Asperity height=80e-6")
fdc_bad_slide(pressure "Loading/Pressure" "--set;Loading/Pressure=0")
fdc_bad_slide(speed "Loading/Sliding speed" "--set;Loading/Sliding speed=-5")
fdc_bad_slide(distance "Run/Max steps" "--set;Run/Max steps=1000")
fdc_bad_slide(layer "Coupling/DEM layer thickness" "--set;Coupling/DEM layer thickness=60e-6")
# the absorbing layer must stay inside the DEM layer (9 h = 31.2 um at d = 2 um > 30 um)
fdc_bad_slide(absorbing_layer "Coupling/Fine damping layer = 9 h.*must be thinner than Coupling/DEM layer thickness" "--set;Coupling/Fine damping layer=9")
fdc_bad_slide(odd_length "Scene/Length" "--set;Scene/Length=62e-6")
fdc_bad_slide(max_cell "Coupling/FE max cell size" "--set;Coupling/FE max cell size=1e-6")
fdc_bad_slide(stage_band "Output/Stage band" "--set;Output/Stage band=2")

# Issue 6: coupled_slide with Model = coupled (the default of slide_quick.prm)
set(COUPLED_SMALL "--set;Scene/Length=60e-6;--set;Scene/Height=60e-6;--set;Coupling/DEM layer thickness=8e-6;--set;Coupling/Fine damping layer=0;--set;Coupling/Overlap cells=2;--set;Run/Sliding distance=1e-6;--set;Output/Output interval=0.1e-6;--set;Output/Snapshots=0,1e-6")
fdc_app_check(coupled_slide_coupled_small_run ${SLIDE} out_slide_coupled ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  ARGS ${COUPLED_SMALL}
  FILES timeseries.csv fragments.csv summary.json snapshots.xdmf cof.png
  JSON "\"model\": \"coupled\""
    "\"fragment_diameter_p90_m\""
    "\"fragments_with_17_up_elements\""
    "\"fe_cells\": [1-9]"
    "\"constraint_residual\": [0-9.]+e-1[0-9]"
    "\"time_share_fem\": 0[.][0-9]"
    "\"damping_share_of_work\": (0[.]0[0-9]*[1-9]|[1-9][.0-9]*e-0[5-9])"
    "\"mean_cof_first_third\"")
add_test(NAME coupled_slide_coupled_deterministic
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} "-DARGS=${COUPLED_SMALL};--set;Output/Picture=false"
    -DPRM=${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out_slide_coupled_det
    -DFILE=timeseries.csv -P ${SCENE}/deterministic_app.cmake)
# the too-thin-layer warning: fires on a 2 um layer (damage in the asperities is
# within 4 d of the band), not on the default quick scene (plastic work reached
# 5.6 um below the valleys in 40 um of coupled sliding; the layer is 30 um, its
# lowest 13.9 um the 4 h absorbing layer, from whose edge the margin counts).
# The small scenes (COUPLED_SMALL: 8 um layers) run without the absorbing layer.
# The recommended layer counts the absorbing layer too: the damage depth + the safe
# distance (8 um) + 13.9 um >= 20 um (without the absorbing layer it would be < 15 um)
fdc_app_check(coupled_slide_thin_layer_warning ${SLIDE} out_slide_thin ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  ARGS ${COUPLED_SMALL}
    --set "Coupling/DEM layer thickness=2e-6"
    --set Output/Picture=false
  OUTPUT "WARNING: the DEM layer is too thin"
  JSON "\"dem_layer_too_thin\": true")
fdc_app_check(coupled_slide_default_scene_no_warning ${SLIDE} out_slide_default ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  ARGS --set "Run/Sliding distance=4e-6"
    --set "Output/Snapshots=0,4e-6"
    --set Output/Picture=false
  JSON "\"dem_layer_too_thin\": false"
    "\"stable\": true"
    "\"fine_damping_layer_h\": 4"
    "\"recommended_dem_layer_m\": [2-9][.][0-9]+e-05")
# the graded absorber's options (Fine damping ramp power, Fine damping rotations;
# parameters/wave_burst.prm) in the coupled scene: a 2 h layer (6.9 um of the
# small scene's 8 um DEM layers) rising as t^3 with the rotations damped runs
# stable, records the options and closes its energy balance (< 1 % of the work;
# measured 0.18 %, the default small run 0.20 %)
fdc_app_check(coupled_slide_graded_absorber ${SLIDE} out_slide_graded ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  ARGS ${COUPLED_SMALL}
    --set "Coupling/Fine damping layer=2"
    --set "Coupling/Fine damping ramp power=3"
    --set "Coupling/Fine damping rotations=true"
    --set Output/Picture=false
  JSON "\"stable\": true"
    "\"fine_damping_ramp_power\": 3"
    "\"fine_damping_rotations\": true"
    "\"fine_damping_layer_h\": 2"
    "\"energy_balance_error\": (-?0[.]00[0-9]|-?[0-9.]+e-0[5-9])")
# the instability detector (issues 6, 7): a time step of 2x the bound (0.628 d/c_p)
# stops the run naming the time step
fdc_app_check(coupled_slide_unstable_time_step ${SLIDE} out_slide_unstable_dt ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  ARGS --set "Model/Model=pure DEM"
    --set "DEM/Time step factor=1.26"
    --set "DEM/Allow unstable time step=true"
    --set "Run/Sliding distance=4e-6"
    --set Output/Snapshots=0
    --set Output/Picture=false
  JSON "\"stable\": false"
  FAILS_WITH "became unstable.*Likely cause: the time step"
  KEEPS_OUTPUT)
# the coupled quick scene without the fine-fluctuation damping stays stable
# (until the band's volumetric forces carried the element weights, it stopped
# here naming the overlap: its FE-end row's mode)
fdc_app_check(coupled_slide_stable_without_fine_damping ${SLIDE} out_slide_undamped_fd ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  ARGS --set "Coupling/Fine damping=0"
    --set "Run/Sliding distance=14e-6"
    --set Output/Snapshots=0
    --set Output/Picture=false
  JSON "\"stable\": true")
fdc_bad_slide(dt_above_bound "DEM/Time step factor" "--set;DEM/Time step factor=1.26")
# Restart: a run stopped by Run/Wall time limit and continued with --restart
# (several times) writes the tables of the run that never stopped, byte for byte,
# coupled and pure DEM; another parameter or no checkpoint is refused
add_test(NAME coupled_slide_restart_continues_exactly
  COMMAND bash ${SCENE}/restart.sh ${SLIDE} ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm ${CMAKE_CURRENT_BINARY_DIR}/out_restart)
# Issue 6: coupled_slide on 2 MPI ranks follows the serial run; restart on 2 ranks
add_test(NAME coupled_slide_two_ranks
  COMMAND bash ${SCENE}/mpi_slide.sh ${MPIEXEC_PROGRAM} ${SLIDE} ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm ${CMAKE_CURRENT_BINARY_DIR}/out_mpi_slide)
set_tests_properties(coupled_slide_two_ranks PROPERTIES ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1")
add_test(NAME wave_test_two_ranks
  COMMAND bash ${SCENE}/mpi_waves.sh ${MPIEXEC_PROGRAM} $<TARGET_FILE:wave_test> ${CMAKE_SOURCE_DIR}/parameters/wave_normal.prm ${CMAKE_CURRENT_BINARY_DIR}/out_mpi_waves)
set_tests_properties(wave_test_two_ranks PROPERTIES ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1")

# Issue 7: the study runner runs a two-variant study, resumes, skips
add_test(NAME study_runner_runs_and_resumes
  COMMAND bash ${SCENE}/study_resume.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/out_study)
set_tests_properties(study_runner_runs_and_resumes PROPERTIES DEPENDS coupled_slide_coupled_small_run)
# Issue 7: the pilot's recommendation follows the damage depth (two constructed scenes)
add_test(NAME coupled_slide_pilot_shallow_vs_deep
  COMMAND bash ${SCENE}/pilot_compare.sh ${SLIDE} ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm ${CMAKE_CURRENT_BINARY_DIR}/out_pilot)
# The AVX-512 / AVX2 clones of the DEM's vectorized loops (whichever this CPU runs) give
# the plain x86-64 code's results bit for bit
add_test(NAME dem_clones_bit_identical
  COMMAND bash ${CMAKE_SOURCE_DIR}/tests/scene/clones_identical.sh
    $<TARGET_FILE:bench_dem_lattice> $<TARGET_FILE:bench_dem_lattice_noclones>)
fdc_app_check(bad_slide_unwritable_output ${SLIDE} /dev/null/fdc ${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm
  FAILS_WITH "/dev/null/fdc")

# Benchmarks (not tests): tests/bench
add_subdirectory(bench)

# Command line: --print-parameters (prm and json) and determinism of a run.
add_test(NAME print_parameters_prm COMMAND ${SPEC} --print-parameters)
set_tests_properties(print_parameters_prm PROPERTIES
  PASS_REGULAR_EXPRESSION "set Poisson ratio +=.*0.295")
add_test(NAME print_parameters_json COMMAND ${SPEC} --print-parameters=json)
set_tests_properties(print_parameters_json PROPERTIES PASS_REGULAR_EXPRESSION "pattern_description")
add_test(NAME specimen_test_deterministic
  COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC}
    "-DARGS=--set;Specimen/Width elements=10;--set;Specimen/Height rows=20;--set;Specimen/Final strain=0.01;--set;Output/Picture=false"
    -DPRM=${CMAKE_SOURCE_DIR}/parameters/specimen_tension.prm
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out_det -DFILE=stress_strain.csv -P ${SCENE}/deterministic_app.cmake)

# Issue 5: the deal.II bulk (fem/); physics tests in Release (deal.II is ~50x
# slower in Debug).
add_executable(fem_tests fem/fem_main.cc fem/test_patch.cc fem/test_tension_fe.cc
  fem/test_waves.cc fem/test_energy_fe.cc fem/test_preload.cc fem/test_locking.cc
  coupling/test_fe_points.cc coupling/test_handshake.cc
  coupling/test_handshake_waves.cc coupling/test_coupled_slide.cc)
target_link_libraries(fem_tests coupling fem dem GTest::gtest)
target_include_directories(fem_tests PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/unit ${CMAKE_SOURCE_DIR}/tests/fem ${CMAKE_SOURCE_DIR}/tests/coupling)
deal_ii_setup_target(fem_tests)
gtest_discover_tests(fem_tests DISCOVERY_TIMEOUT 120)

# Issue 5, test 5: the same problems on 2 MPI ranks and on one.
add_executable(fem_mpi_tests fem/fem_main.cc fem/test_mpi.cc coupling/test_fe_points.cc
  coupling/test_handshake_mpi.cc)
target_link_libraries(fem_mpi_tests coupling fem dem GTest::gtest)
target_include_directories(fem_mpi_tests PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/unit ${CMAKE_SOURCE_DIR}/tests/fem)
deal_ii_setup_target(fem_mpi_tests)
add_test(NAME fem_mpi_two_ranks
  COMMAND ${MPIEXEC_PROGRAM} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:fem_mpi_tests>)
set_tests_properties(fem_mpi_two_ranks PROPERTIES ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1")

# Issue 5: specimen_test with Model = FEM, serial and under mpirun; bad input
set(FEM_PRM ${CMAKE_SOURCE_DIR}/parameters/specimen_fem.prm)
set(FEM_SMALL "--set;Specimen/Width elements=16;--set;Specimen/Height rows=32;--set;Specimen/Final strain=0.01")
fdc_app_check(specimen_test_fem_small_run ${SPEC} out_fem ${FEM_PRM}
  ARGS ${FEM_SMALL}
  FILES stress_strain.csv summary.json fem_0000.pvtu fem_0001.pvtu fem_0001.0000.vtu
  JSON "\"model\": \"FEM\""
    "\"youngs_modulus_Pa\": 1\\.1[78]"
    "\"yield_stress_Pa\": 3[56]")
fdc_app_check(specimen_test_fem_mpirun "${MPIEXEC_PROGRAM};--allow-run-as-root;--oversubscribe;-np;2;${SPEC}" out_fem_mpi ${FEM_PRM}
  ARGS ${FEM_SMALL}
    --set Output/Picture=false
  FILES stress_strain.csv summary.json fem_0001.pvtu fem_0001.0000.vtu fem_0001.0001.vtu
  JSON "\"model\": \"FEM\""
    "\"youngs_modulus_Pa\": 1\\.1[78]")
function(fdc_bad_fem name msg)
  fdc_app_check(bad_fem_${name} ${SPEC} out_bad_fem_${name} ${FEM_PRM} ARGS ${ARGN} FAILS_WITH "${msg}")
endfunction()
fdc_bad_fem(negative_size "FEM/Cell size" "--set;FEM/Cell size=-1e-6")
fdc_bad_fem(growth_ratio "FEM/Growth ratio" "--set;FEM/Growth ratio=0.5")
fdc_bad_fem(dt_above_bound "stability bound" "--set;FEM/Time step=1e-8")
fdc_bad_fem(max_below_face "FEM/Max cell size" "--set;FEM/Max cell size=1e-6")
fdc_bad_fem(failure_load "Model = FEM supports" "--set;Specimen/Load=tension to failure")

# Issue 6: wave_test (one small case) and bad input
set(WAVE $<TARGET_FILE:wave_test>)
fdc_app_check(wave_test_small_run ${WAVE} out_wave ${CMAKE_SOURCE_DIR}/parameters/wave_normal.prm
  ARGS --set "Waves/Wave types=P"
    --set Waves/Directions=dem_to_fem
    --set "Waves/Wavelengths over h=8"
  FILES waves.csv summary.json waves.png
  JSON "\"cases\": 1"
    "\"cases_meeting_gates\": 1")
fdc_app_check(bad_wave_angle ${WAVE} out_bad_wave ${CMAKE_SOURCE_DIR}/parameters/wave_normal.prm
  ARGS --set "Waves/Incidence angles=80"
  FAILS_WITH "Incidence angles")

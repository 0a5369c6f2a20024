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
  unit/test_weighted_lattice.cc)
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
set(SPEC $<TARGET_FILE:specimen_test>)
add_test(NAME specimen_test_small_run
  COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_small
    "-DARGS=--set;Specimen/Width elements=12;--set;Specimen/Height rows=24;--set;Specimen/Final strain=0.01;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_small;${CMAKE_SOURCE_DIR}/parameters/specimen_tension.prm"
    "-DEXPECT_FILES=stress_strain.csv;summary.json" -P ${SCENE}/run_app_check.cmake)
function(fdc_bad_input name prm msg)
  add_test(NAME bad_input_${name}
    COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_bad_${name}
      "-DARGS=--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_bad_${name};${prm}"
      -DEXPECT_FAIL=ON "-DEXPECT_MSG=${msg}" -P ${SCENE}/run_app_check.cmake)
endfunction()
fdc_bad_input(malformed ${SCENE}/bad/malformed.prm "Line <3> of file")
fdc_bad_input(unknown ${SCENE}/bad/unknown.prm "Densityy")
fdc_bad_input(negative_modulus ${SCENE}/bad/negative_modulus.prm "Youngs modulus")
fdc_bad_input(poisson ${SCENE}/bad/poisson.prm "Poisson ratio")
fdc_bad_input(weld_pressures ${SCENE}/bad/weld_pressures.prm "Cold welding/Pressure 1")
fdc_bad_input(fracture_strain ${SCENE}/bad/fracture_strain.prm "Fracture strain")

# Issue 3: tension to failure and press and shear, small and fast
add_test(NAME specimen_test_failure_small
  COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_failure
    "-DARGS=--set;Specimen/Width elements=10;--set;Specimen/Height rows=24;--set;Fracture/Work to fracture=30e6;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_failure;${CMAKE_SOURCE_DIR}/parameters/specimen_failure.prm"
    "-DEXPECT_FILES=stress_strain.csv;summary.json"
    "-DEXPECT_JSON=\"failed\": true;\"failure_strain\": 0\\.;\"ultimate_stress_Pa\": [1-9];\"plastic_work_at_fracture_J_per_m3\": 3[0-9]+;\"pieces\": 2"
    -P ${SCENE}/run_app_check.cmake)
add_test(NAME specimen_test_press_shear_small
  COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_press_shear
    "-DARGS=--set;Press and shear/Width elements=8;--set;Press and shear/Block rows=4;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_press_shear;${CMAKE_SOURCE_DIR}/parameters/press_shear.prm"
    "-DEXPECT_FILES=press_shear.csv;summary.json"
    "-DEXPECT_JSON=\"welded_fraction\": 0\\.[1-9]|\"welded_fraction\": 1;\"welded_pairs\": [0-9];\"friction_coefficient\": 1"
    -P ${SCENE}/run_app_check.cmake)
add_test(NAME dt_above_bound_refused
  COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_bad_dt
    "-DARGS=--set;DEM/Time step=1e-9;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_bad_dt;${CMAKE_SOURCE_DIR}/parameters/specimen_tension.prm"
    -DEXPECT_FAIL=ON "-DEXPECT_MSG=stability bound" -P ${SCENE}/run_app_check.cmake)

# Issue 4: coupled_slide on a small scene; bad input
find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec REQUIRED)
set(SLIDE $<TARGET_FILE:coupled_slide>)
set(SLIDE_SMALL "--set;Model/Model=pure DEM;--set;Scene/Length=60e-6;--set;Scene/Height=50e-6;--set;Run/Sliding distance=1e-6;--set;Output/Output interval=0.1e-6;--set;Output/Snapshots=0,1e-6")
add_test(NAME coupled_slide_small_run
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_slide
    "-DARGS=${SLIDE_SMALL};--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_slide;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    "-DEXPECT_FILES=timeseries.csv;fragments.csv;summary.json;snapshots.xdmf;snapshot_0000.h5;snapshot_0001.h5;cof.png;zone_0001.png"
    "-DEXPECT_JSON=\"lower_sm_m\": [0-9];\"mean_cof_first_third\";\"stages\": \"[I, ]+;\"mean_cof_stage_II\";\"fragments\";\"energy_balance_error\";\"friction_coefficient\": 0.3"
    -P ${SCENE}/run_app_check.cmake)
add_test(NAME coupled_slide_deterministic
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} "-DARGS=${SLIDE_SMALL};--set;Output/Picture=false"
    -DPRM=${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out_slide_det
    -DFILE=timeseries.csv -P ${SCENE}/deterministic_app.cmake)
function(fdc_bad_slide name msg)
  add_test(NAME bad_slide_${name}
    COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_bad_slide_${name}
      "-DARGS=${ARGN};--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_bad_slide_${name};${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
      -DEXPECT_FAIL=ON "-DEXPECT_MSG=${msg}" -P ${SCENE}/run_app_check.cmake)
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
add_test(NAME coupled_slide_coupled_small_run
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_slide_coupled
    "-DARGS=${COUPLED_SMALL};--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_slide_coupled;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    "-DEXPECT_FILES=timeseries.csv;fragments.csv;summary.json;snapshots.xdmf;cof.png"
    "-DEXPECT_JSON=\"model\": \"coupled\";\"fragment_diameter_p90_m\";\"fragments_with_17_up_elements\";\"fe_cells\": [1-9];\"constraint_residual\": [0-9.]+e-1[0-9];\"time_share_fem\": 0[.][0-9];\"mean_cof_first_third\""
    -P ${SCENE}/run_app_check.cmake)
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
add_test(NAME coupled_slide_thin_layer_warning
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_slide_thin
    "-DARGS=${COUPLED_SMALL};--set;Coupling/DEM layer thickness=2e-6;--set;Output/Picture=false;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_slide_thin;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    "-DEXPECT_OUTPUT=WARNING: the DEM layer is too thin"
    "-DEXPECT_JSON=\"dem_layer_too_thin\": true"
    -P ${SCENE}/run_app_check.cmake)
add_test(NAME coupled_slide_default_scene_no_warning
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_slide_default
    "-DARGS=--set;Run/Sliding distance=4e-6;--set;Output/Snapshots=0,4e-6;--set;Output/Picture=false;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_slide_default;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    "-DEXPECT_JSON=\"dem_layer_too_thin\": false;\"stable\": true;\"fine_damping_layer_h\": 4;\"recommended_dem_layer_m\": [2-9][.][0-9]+e-05"
    -P ${SCENE}/run_app_check.cmake)
# the graded absorber's options (Fine damping ramp power, Fine damping rotations;
# parameters/wave_burst.prm) in the coupled scene: a 2 h layer (6.9 um of the
# small scene's 8 um DEM layers) rising as t^3 with the rotations damped runs
# stable, records the options and closes its energy balance (< 1 % of the work;
# measured 0.18 %, the default small run 0.20 %)
add_test(NAME coupled_slide_graded_absorber
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_slide_graded
    "-DARGS=${COUPLED_SMALL};--set;Coupling/Fine damping layer=2;--set;Coupling/Fine damping ramp power=3;--set;Coupling/Fine damping rotations=true;--set;Output/Picture=false;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_slide_graded;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    "-DEXPECT_JSON=\"stable\": true;\"fine_damping_ramp_power\": 3;\"fine_damping_rotations\": true;\"fine_damping_layer_h\": 2;\"energy_balance_error\": (-?0[.]00[0-9]|-?[0-9.]+e-0[5-9])"
    -P ${SCENE}/run_app_check.cmake)
# the instability detector (issues 6, 7): a time step of 2x the bound (0.628 d/c_p)
# stops the run naming the time step
add_test(NAME coupled_slide_unstable_time_step
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_slide_unstable_dt
    "-DARGS=--set;Model/Model=pure DEM;--set;DEM/Time step factor=1.26;--set;DEM/Allow unstable time step=true;--set;Run/Sliding distance=4e-6;--set;Output/Snapshots=0;--set;Output/Picture=false;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_slide_unstable_dt;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    -DEXPECT_FAIL=ON -DKEEPS_OUTPUT=ON "-DEXPECT_MSG=became unstable.*Likely cause: the time step"
    "-DEXPECT_JSON=\"stable\": false"
    -P ${SCENE}/run_app_check.cmake)
# the coupled quick scene without the fine-fluctuation damping stays stable
# (until the band's volumetric forces carried the element weights, it stopped
# here naming the overlap: its FE-end row's mode)
add_test(NAME coupled_slide_stable_without_fine_damping
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_slide_undamped_fd
    "-DARGS=--set;Coupling/Fine damping=0;--set;Run/Sliding distance=14e-6;--set;Output/Snapshots=0;--set;Output/Picture=false;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_slide_undamped_fd;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    "-DEXPECT_JSON=\"stable\": true"
    -P ${SCENE}/run_app_check.cmake)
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
add_test(NAME bad_slide_unwritable_output
  COMMAND ${CMAKE_COMMAND} -DAPP=${SLIDE} -DOUTDIR=/dev/null/fdc
    "-DARGS=--set;Output/Directory=/dev/null/fdc;${CMAKE_SOURCE_DIR}/parameters/slide_quick.prm"
    -DEXPECT_FAIL=ON "-DEXPECT_MSG=/dev/null/fdc" -P ${SCENE}/run_app_check.cmake)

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
add_test(NAME specimen_test_fem_small_run
  COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_fem
    "-DARGS=${FEM_SMALL};--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_fem;${FEM_PRM}"
    "-DEXPECT_FILES=stress_strain.csv;summary.json;fem_0000.pvtu;fem_0001.pvtu;fem_0001.0000.vtu"
    "-DEXPECT_JSON=\"model\": \"FEM\";\"youngs_modulus_Pa\": 1\\.1[78];\"yield_stress_Pa\": 3[56]"
    -P ${SCENE}/run_app_check.cmake)
add_test(NAME specimen_test_fem_mpirun
  COMMAND ${CMAKE_COMMAND} "-DAPP=${MPIEXEC_PROGRAM};--allow-run-as-root;--oversubscribe;-np;2;${SPEC}"
    -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_fem_mpi
    "-DARGS=${FEM_SMALL};--set;Output/Picture=false;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_fem_mpi;${FEM_PRM}"
    "-DEXPECT_FILES=stress_strain.csv;summary.json;fem_0001.pvtu;fem_0001.0000.vtu;fem_0001.0001.vtu"
    "-DEXPECT_JSON=\"model\": \"FEM\";\"youngs_modulus_Pa\": 1\\.1[78]"
    -P ${SCENE}/run_app_check.cmake)
function(fdc_bad_fem name msg)
  add_test(NAME bad_fem_${name}
    COMMAND ${CMAKE_COMMAND} -DAPP=${SPEC} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_bad_fem_${name}
      "-DARGS=${ARGN};--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_bad_fem_${name};${FEM_PRM}"
      -DEXPECT_FAIL=ON "-DEXPECT_MSG=${msg}" -P ${SCENE}/run_app_check.cmake)
endfunction()
fdc_bad_fem(negative_size "FEM/Cell size" "--set;FEM/Cell size=-1e-6")
fdc_bad_fem(growth_ratio "FEM/Growth ratio" "--set;FEM/Growth ratio=0.5")
fdc_bad_fem(dt_above_bound "stability bound" "--set;FEM/Time step=1e-8")
fdc_bad_fem(max_below_face "FEM/Max cell size" "--set;FEM/Max cell size=1e-6")
fdc_bad_fem(failure_load "Model = FEM supports" "--set;Specimen/Load=tension to failure")

# Issue 6: wave_test (one small case) and bad input
set(WAVE $<TARGET_FILE:wave_test>)
add_test(NAME wave_test_small_run
  COMMAND ${CMAKE_COMMAND} -DAPP=${WAVE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_wave
    "-DARGS=--set;Waves/Wave types=P;--set;Waves/Directions=dem_to_fem;--set;Waves/Wavelengths over h=8;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_wave;${CMAKE_SOURCE_DIR}/parameters/wave_normal.prm"
    "-DEXPECT_FILES=waves.csv;summary.json;waves.png"
    "-DEXPECT_JSON=\"cases\": 1;\"cases_meeting_gates\": 1"
    -P ${SCENE}/run_app_check.cmake)
add_test(NAME bad_wave_angle
  COMMAND ${CMAKE_COMMAND} -DAPP=${WAVE} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/out_bad_wave
    "-DARGS=--set;Waves/Incidence angles=80;--set;Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/out_bad_wave;${CMAKE_SOURCE_DIR}/parameters/wave_normal.prm"
    -DEXPECT_FAIL=ON "-DEXPECT_MSG=Incidence angles" -P ${SCENE}/run_app_check.cmake)

include(GoogleTest)

add_executable(unit_tests test_contact_law.cpp test_energy.cpp test_fcc_lattice.cpp test_input.cpp
                          test_packing.cpp test_measurement.cpp test_micromechanics.cpp test_strain_measures.cpp
                          test_continuum_cases.cpp test_contact_kernel.cpp test_contact_list.cpp test_calibration.cpp
                          test_measured_loop.cpp test_work_split.cpp test_post_peak_stop.cpp)
target_link_libraries(unit_tests PRIVATE dem_io verification calibration GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# CTest runs tests side by side: one OpenMP thread each, and no spinning, so they do not fight for the
# two cores. Tests that compare thread counts set them explicitly.
set(test_env "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${test_env}")

add_executable(integration_tests test_uniaxial.cpp test_laboratory.cpp test_checkpoint.cpp test_effects.cpp
                                 test_calibration_run.cpp test_measured_loop_run.cpp)
target_link_libraries(integration_tests PRIVATE dem_io verification calibration GTest::gtest_main)
gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow.*"
                     PROPERTIES LABELS integration ENVIRONMENT "${test_env}")
# Suites named *Slow (the measured-data loop's blind cases, 10-20 min each): label slow,
# left out of scripts/run-tests.sh (the suite stays under 20 min); `ctest --test-dir build -L slow`.
gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow.*" TEST_LIST integration_slow_tests
                     PROPERTIES LABELS slow TIMEOUT 3600 ENVIRONMENT "${test_env}")

# The command line: bad input gives a one-line error and a non-zero exit, and leaves no summary.
set(rockdem_exe $<TARGET_FILE:rockdem>)
foreach(case
    "negative_modulus|--set|contact.E_c_GPa=-5|contact.E_c_GPa"
    "impossible_porosity|--set|specimen.porosity=0.1|specimen.porosity"
    "unknown_key|--set|contact.bogus=1|unknown input key"
    "nan_value|--set|contact.tensile_MPa=nan|finite"
    "missing_packing|--set|specimen.file=/nonexistent.csv|cannot be opened"
    "missing_platen_mesh|--set|platens.mesh_file=/nonexistent.msh|platens.mesh_file.*cannot be opened")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 flag)
  list(GET parts 2 value)
  list(GET parts 3 message)
  add_test(NAME cli_bad_input_${name}
           COMMAND ${rockdem_exe} run ${flag} ${value} --out ${CMAKE_CURRENT_BINARY_DIR}/cli_${name})
  set_tests_properties(cli_bad_input_${name} PROPERTIES WILL_FAIL TRUE)
  # Its own directory: CTest runs the pair side by side, and two runs writing one directory race.
  add_test(NAME cli_bad_input_${name}_message
           COMMAND ${rockdem_exe} run ${flag} ${value} --out ${CMAKE_CURRENT_BINARY_DIR}/cli_${name}_message)
  set_tests_properties(cli_bad_input_${name}_message PROPERTIES PASS_REGULAR_EXPRESSION "rockdem: .*${message}")
endforeach()
add_test(NAME cli_pack_scale_of_a_file
         COMMAND ${rockdem_exe} pack --scale 10 --set specimen.file=/nonexistent.csv --out ${CMAKE_CURRENT_BINARY_DIR}/cli_scale)
set_tests_properties(cli_pack_scale_of_a_file PROPERTIES PASS_REGULAR_EXPRESSION "rockdem: --scale .*cannot scale specimen.file")
add_test(NAME cli_bench_scale_with_packing
         COMMAND ${rockdem_exe} bench --scale 10 --packing ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt --out ${CMAKE_CURRENT_BINARY_DIR}/cli_bench_scale)
set_tests_properties(cli_bench_scale_with_packing PROPERTIES PASS_REGULAR_EXPRESSION "excludes")
add_test(NAME cli_missing_input_file COMMAND ${rockdem_exe} run /nonexistent/input.yaml)
set_tests_properties(cli_missing_input_file PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_version COMMAND ${rockdem_exe} --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "rockdem [0-9]+\\.[0-9]+")

# A small end-to-end run: summary.json with the documented keys, VTK series and histories.
add_test(NAME cli_run_small_uniaxial
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=${rockdem_exe} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
set_tests_properties(cli_run_small_uniaxial PROPERTIES LABELS integration)

# Checkpoints: killed part-way and resumed with --resume DIR, a run ends as an uninterrupted one.
add_test(NAME cli_resume_after_kill
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=${rockdem_exe} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_resume
                 -DKILL_AFTER_S=2.5 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_resume.cmake)
set_tests_properties(cli_resume_after_kill PROPERTIES LABELS integration)
# The same with every effect that keeps state switched on (tests/check_resume.cmake: EFFECTS).
add_test(NAME cli_resume_after_kill_with_effects
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=${rockdem_exe} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_resume_effects
                 -DKILL_AFTER_S=4
                 "-DEFFECTS=effects.bond_moments.bending_stiffness_factor=1,effects.bond_moments.twisting_stiffness_factor=1,effects.microcracks.fraction=0.1,effects.end_non_flatness.tilt_um=5,effects.machine_compliance.stiffness_N_per_m=2e8"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_resume.cmake)
set_tests_properties(cli_resume_after_kill_with_effects PROPERTIES LABELS integration)
add_test(NAME cli_resume_not_a_run_dir COMMAND ${rockdem_exe} run --resume ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_resume_not_a_run_dir PROPERTIES PASS_REGULAR_EXPRESSION "rockdem: --resume .*not a run directory")

# The deal.II elasticity (fem/) against closed forms and its convergence order.
add_executable(fem_tests test_fem_elastic.cpp test_axisymmetric.cpp)
target_link_libraries(fem_tests PRIVATE fem GTest::gtest_main)
gtest_discover_tests(fem_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${test_env}")

# Deformable FEM platens coupled to the DEM specimen (coupling/).
add_executable(coupling_tests test_fem_platen.cpp)
target_link_libraries(coupling_tests PRIVATE coupling GTest::gtest_main)
target_compile_definitions(coupling_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(coupling_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration ENVIRONMENT "${test_env}")
add_test(NAME cli_run_fem_platens
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=${rockdem_exe} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_fem
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fem_run.cmake)
set_tests_properties(cli_run_fem_platens PROPERTIES LABELS integration)

# The verification harness as an integration test (issue 5): every case of the quick suite passes.
add_test(NAME verify_elastic_quick COMMAND $<TARGET_FILE:verify> --suite elastic --quick --threads 1
         --out ${CMAKE_CURRENT_BINARY_DIR}/verify_quick)
# 97 s on the machine of stop 8, 594 s on the slower one of stop 9 (-j 2): its own limit, above
# the suite's 900 s default, so a slow machine does not fail it.
set_tests_properties(verify_elastic_quick PROPERTIES LABELS integration TIMEOUT 2400)

# calibrate: the same history with 1 process and 2 MPI ranks; bad input gives one line and exit 2.
set(calibrate_exe $<TARGET_FILE:calibrate>)
add_test(NAME cli_calibrate_mpi_ranks_agree
         COMMAND ${CMAKE_COMMAND} -DCALIBRATE=${calibrate_exe} -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/calibrate_ranks -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibrate_ranks.cmake)
set_tests_properties(cli_calibrate_mpi_ranks_agree PROPERTIES LABELS integration)
# The measured-data loop's programs (issue 13): make-dataset keeps its key apart, the loop writes its
# report; bad input gives one line and exit 2.
set(make_dataset_exe $<TARGET_FILE:make-dataset>)
set(verify_exe $<TARGET_FILE:verify>)
add_test(NAME cli_measured_loop
         COMMAND ${CMAKE_COMMAND} -DMAKE_DATASET=${make_dataset_exe} -DVERIFY=${verify_exe}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/measured_loop -P ${CMAKE_CURRENT_SOURCE_DIR}/check_measured_loop.cmake)
set_tests_properties(cli_measured_loop PROPERTIES LABELS integration)
add_test(NAME cli_make_dataset_key_inside COMMAND ${make_dataset_exe} --quick --out ${CMAKE_CURRENT_BINARY_DIR}/md_bad
         --key ${CMAKE_CURRENT_BINARY_DIR}/md_bad/key.json)
set_tests_properties(cli_make_dataset_key_inside PROPERTIES PASS_REGULAR_EXPRESSION
                     "^make-dataset: --key .* lies inside --out .*: the key must stay outside the dataset\n$")
add_test(NAME cli_make_dataset_unknown_effect COMMAND ${make_dataset_exe} --quick --out ${CMAKE_CURRENT_BINARY_DIR}/md_bad2
         --key ${CMAKE_CURRENT_BINARY_DIR}/md_bad2_key.json --effect gremlins=1)
set_tests_properties(cli_make_dataset_unknown_effect PROPERTIES PASS_REGULAR_EXPRESSION
                     "^make-dataset: unknown effect 'gremlins' \\(valid: bond_strength, .*\\)\n$")
add_test(NAME cli_make_dataset_test_set_specimen COMMAND ${make_dataset_exe} --quick --out ${CMAKE_CURRENT_BINARY_DIR}/md_bad3
         --key ${CMAKE_CURRENT_BINARY_DIR}/md_bad3_key.json --test-set specimen.seed=2)
set_tests_properties(cli_make_dataset_test_set_specimen PROPERTIES PASS_REGULAR_EXPRESSION
                     "^make-dataset: --test-set specimen.seed=2: a specimen key shapes the packing; give it with --set\n$")
add_test(NAME cli_verify_measured_without_data COMMAND ${verify_exe} --suite measured --out ${CMAKE_CURRENT_BINARY_DIR}/vm_bad)
set_tests_properties(cli_verify_measured_without_data PROPERTIES PASS_REGULAR_EXPRESSION "^verify: --suite measured needs --data DATASET\n$")
add_test(NAME cli_verify_measured_malformed_data COMMAND ${verify_exe} --suite measured --data ${CMAKE_CURRENT_SOURCE_DIR}
         --out ${CMAKE_CURRENT_BINARY_DIR}/vm_bad)
set_tests_properties(cli_verify_measured_malformed_data PROPERTIES PASS_REGULAR_EXPRESSION "^verify: dataset: '.*' does not exist\n$")
add_test(NAME cli_calibrate_missing_dataset COMMAND ${calibrate_exe} --target ${CMAKE_CURRENT_BINARY_DIR}/no_such_dataset --out ${CMAKE_CURRENT_BINARY_DIR}/calibrate_bad)
set_tests_properties(cli_calibrate_missing_dataset PROPERTIES PASS_REGULAR_EXPRESSION "^calibrate: dataset: '.*no_such_dataset' does not exist\n$")
add_test(NAME cli_calibrate_reversed_bounds COMMAND ${calibrate_exe} --target ${PROJECT_SOURCE_DIR}/data/ldb_granite_martin1997 --c-MPa 500,100 --out ${CMAKE_CURRENT_BINARY_DIR}/calibrate_bad)
set_tests_properties(cli_calibrate_reversed_bounds PROPERTIES PASS_REGULAR_EXPRESSION "--c-MPa needs two numbers lo,hi with lo <= hi")
# An --input file is read for the base parameters (a key it does not know is refused by name).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/input_unknown_key.yaml "contact:\n  interaction_range: 1.5\n  cohesion_kPa: 3\n")
add_test(NAME cli_calibrate_input_unknown_key COMMAND ${calibrate_exe} --target ${PROJECT_SOURCE_DIR}/data/ldb_granite_martin1997
         --input ${CMAKE_CURRENT_BINARY_DIR}/input_unknown_key.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/calibrate_bad)
set_tests_properties(cli_calibrate_input_unknown_key PROPERTIES PASS_REGULAR_EXPRESSION "^calibrate: unknown input key 'contact.cohesion_kPa'")
add_test(NAME cli_verify_measured_input_unknown_key COMMAND ${verify_exe} --suite measured --data ${PROJECT_SOURCE_DIR}/data/ldb_granite_martin1997
         --input ${CMAKE_CURRENT_BINARY_DIR}/input_unknown_key.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/vm_bad)
set_tests_properties(cli_verify_measured_input_unknown_key PROPERTIES PASS_REGULAR_EXPRESSION "^verify: unknown input key 'contact.cohesion_kPa'")
add_test(NAME cli_verify_measured_unknown_realizations COMMAND ${verify_exe} --suite measured --data ${PROJECT_SOURCE_DIR}/data/ldb_granite_martin1997
         --realizations shuffled --out ${CMAKE_CURRENT_BINARY_DIR}/vm_bad)
set_tests_properties(cli_verify_measured_unknown_realizations PROPERTIES PASS_REGULAR_EXPRESSION
                     "^verify: --realizations 'shuffled': give strength-scaling or bond-order\n$")
add_test(NAME cli_verify_elastic_refuses_input COMMAND ${verify_exe} --suite elastic --input ${PROJECT_SOURCE_DIR}/examples/ldb_calibrated.yaml
         --out ${CMAKE_CURRENT_BINARY_DIR}/ve_bad)
set_tests_properties(cli_verify_elastic_refuses_input PROPERTIES PASS_REGULAR_EXPRESSION "^verify: --data, --input, --resume, --realizations and --fit-ks-kn belong to --suite measured")
add_test(NAME cli_verify_elastic_refuses_fit_ks_kn COMMAND ${verify_exe} --suite elastic --fit-ks-kn --out ${CMAKE_CURRENT_BINARY_DIR}/ve_bad)
set_tests_properties(cli_verify_elastic_refuses_fit_ks_kn PROPERTIES PASS_REGULAR_EXPRESSION "^verify: --data, --input, --resume, --realizations and --fit-ks-kn belong to --suite measured")
add_test(NAME cli_calibrate_replicates_with_noise_packings COMMAND ${calibrate_exe} --target ${PROJECT_SOURCE_DIR}/data/ldb_granite_martin1997
         --replicates 2 --noise-packings 3 --out ${CMAKE_CURRENT_BINARY_DIR}/calibrate_replicates_bad)
set_tests_properties(cli_calibrate_replicates_with_noise_packings PROPERTIES PASS_REGULAR_EXPRESSION
                     "^calibrate: --replicates 2: valid 1 or more, and above 1 only with --noise-packings 1")
add_test(NAME cli_calibrate_budget_below_design COMMAND ${calibrate_exe} --target ${PROJECT_SOURCE_DIR}/data/ldb_granite_martin1997 --quick --budget 3 --out ${CMAKE_CURRENT_BINARY_DIR}/calibrate_small_budget)
set_tests_properties(cli_calibrate_budget_below_design PROPERTIES PASS_REGULAR_EXPRESSION "--budget 3 is below the start design of 8")

# The command-line tests too, like the gtests above: one OpenMP thread each and no spinning (a test
# that wants threads asks with --threads), so two side by side do not fight for the cores:
# cli_measured_loop took 148 s beside another test with the default two spinning threads, 44 s
# with these.
get_property(command_line_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${command_line_tests} PROPERTIES ENVIRONMENT "${test_env}")
# Under the sanitizers, OpenMPI's MPI_Init in calibrate leaves allocations that LeakSanitizer reports
# from libraries without symbols ("unknown module"; a suppression by library name did not match
# them): calibrate's command-line tests run there without leak detection, the other checks on.
if(ROCKDEM_SANITIZE)
  foreach(t ${command_line_tests})
    if(t MATCHES "^cli_calibrate_")
      set_tests_properties(${t} PROPERTIES ENVIRONMENT "${test_env};LSAN_OPTIONS=detect_leaks=0")
    endif()
  endforeach()
endif()

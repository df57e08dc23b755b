find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests: one executable, explicit source list.
add_executable(sipdem_tests
  test_geometry.cpp
  test_host_rotation.cpp
  test_spheropolygon.cpp
  test_convex_pieces.cpp
  test_cover.cpp
  test_spheropolygon_dynamics.cpp
  test_pair_clearance.cpp
  test_contact_law.cpp
  test_friction.cpp
  test_measures.cpp
  test_silo.cpp
  test_clogging.cpp
  test_outlet.cpp
  test_case_file.cpp
  test_siphpm.cpp
  test_siphpm_reference.cpp
  test_checkpoint.cpp
  test_fields.cpp
  test_frame_output.cpp
  test_neighbor.cpp
  test_damping_rule.cpp
  test_probe.cpp
  test_outline.cpp
  test_outline_dynamics.cpp
  test_mixture.cpp
  test_mixture_siphpm.cpp
  test_thread_choice.cpp
  test_work_split.cpp
)
target_compile_options(sipdem_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_tests PRIVATE sipdem_io GTest::gtest_main)
target_link_libraries(sipdem_tests PRIVATE PkgConfig::CAIRO)  # reads snapshots back
target_compile_definitions(sipdem_tests PRIVATE
  SIPDEM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  SIPDEM_BINARY="$<TARGET_FILE:sipdem>")
add_dependencies(sipdem_tests sipdem)
# Label `unit`: what the sanitizer build runs (CMakePresets.json, test preset asan).
# One OpenMP thread per unit test: their worlds are tiny, and with ctest -j2 two
# spinning thread teams on two cores slow each other down a hundredfold.
# The validations that take half a minute or more carry the label `long` instead
# (`ctest -L long`); the quick start's test command and the sanitizer build leave them out.
set(SIPDEM_LONG_UNIT_TESTS "ProbeConvergence.*:ResidualHeap.FlatSilo*")
gtest_discover_tests(sipdem_tests TEST_FILTER "-${SIPDEM_LONG_UNIT_TESTS}" DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
gtest_discover_tests(sipdem_tests TEST_FILTER "${SIPDEM_LONG_UNIT_TESTS}" DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS long ENVIRONMENT OMP_NUM_THREADS=1)

# End to end: the hopper runs are the setup tests of the CTest fixture `e2e`; each runs
# the program once (one thread unless the run names its own --threads, so parallel ctest
# jobs do not contend), and the checks, which require the fixture, read the files they wrote.
set(E2E_DIR ${CMAKE_BINARY_DIR}/e2e)
set(E2E_CASE ${PROJECT_SOURCE_DIR}/examples/small_hopper.toml)
function(sipdem_e2e_run name)
  set(threads --threads 1)
  set(serial FALSE)
  if("--threads" IN_LIST ARGN)  # a multi-threaded run gets the machine to itself
    set(threads "")
    set(serial TRUE)
  endif()
  add_test(NAME e2e.clean.${name} COMMAND ${CMAKE_COMMAND} -E rm -rf ${E2E_DIR}/${name})
  add_test(NAME e2e.run.${name} COMMAND sipdem run ${E2E_CASE} --out ${E2E_DIR}/${name} ${threads} ${ARGN})
  set_tests_properties(e2e.run.${name} PROPERTIES RUN_SERIAL ${serial})
  set_tests_properties(e2e.clean.${name} PROPERTIES FIXTURES_SETUP e2e_clean_${name})
  set_tests_properties(e2e.run.${name} PROPERTIES FIXTURES_SETUP e2e FIXTURES_REQUIRED e2e_clean_${name})
endfunction()
sipdem_e2e_run(rigid)
sipdem_e2e_run(siphpm --set subspheres.model=siphpm)
sipdem_e2e_run(rigid_no_frames --set output.frame_interval=0)  # the pinned fingerprint
sipdem_e2e_run(siphpm_stiff --set subspheres.model=siphpm --set subspheres.restoring_stiffness=2.0e5)
# Four more seeds of rigid and stiff-skin siphpm: one realisation of 300 grains has a
# flow rate scattered by about 8 %, too much to compare the models on one seed.
foreach(seed 2 3 4 5)
  sipdem_e2e_run(rigid_seed${seed} --set simulation.seed=${seed} --set output.frame_interval=0)
  sipdem_e2e_run(siphpm_stiff_seed${seed} --set simulation.seed=${seed} --set output.frame_interval=0
    --set subspheres.model=siphpm --set subspheres.restoring_stiffness=2.0e5)
endforeach()
# The same runs on two threads: results must be bitwise identical (test_end_to_end.cpp).
sipdem_e2e_run(rigid_2threads --threads 2)
sipdem_e2e_run(siphpm_2threads --threads 2 --set subspheres.model=siphpm)
# And with the thread count chosen by timing (simulation.threads = 0).
sipdem_e2e_run(rigid_auto_threads --threads 0)
# The spheropolygon representation, on one and two threads. Seed 2: under this
# representation seed 1 clogs the 25 mm orifice (8.7 d_eq, where clogs happen now and
# then), and these tests need a run that empties.
sipdem_e2e_run(spheropolygon --set particles.representation=spheropolygon --set simulation.seed=2)
sipdem_e2e_run(spheropolygon_2threads --threads 2 --set particles.representation=spheropolygon
  --set simulation.seed=2)
# Concave crosses under the spheropolygon representation (convex pieces on one host).
set(E2E_CASE ${PROJECT_SOURCE_DIR}/examples/hopper_cross.toml)
sipdem_e2e_run(cross_spheropolygon --set particles.representation=spheropolygon --set particles.count=300
  --set output.frame_interval=0)
set(E2E_CASE ${PROJECT_SOURCE_DIR}/examples/small_hopper.toml)

add_executable(sipdem_e2e_tests test_end_to_end.cpp)
target_compile_options(sipdem_e2e_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_e2e_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(sipdem_e2e_tests PRIVATE SIPDEM_E2E_DIR="${E2E_DIR}")
gtest_discover_tests(sipdem_e2e_tests DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED e2e)

# `sipdem bench` takes its lists comma separated, models included, and prints the siphpm /
# rigid ratio (a few steps of the smallest case: the command, not the figures).
add_test(NAME cli.bench_models COMMAND sipdem bench --models rigid,siphpm --counts 2000 --threads 1 --warmup 20
  --steps 10)
set_tests_properties(cli.bench_models PROPERTIES
  PASS_REGULAR_EXPRESSION "siphpm / rigid, 2000 particles, 1 thread\\(s\\): [0-9]")
# With one and two threads it also times two one-thread runs at once, the machine's ceiling
# for the two-thread speed-up.
add_test(NAME cli.bench_thread_ceiling COMMAND sipdem bench --models rigid --counts 2000 --threads 1,2 --warmup 20
  --steps 10)
set_tests_properties(cli.bench_thread_ceiling PROPERTIES RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "rigid 2000: 2 threads / 1 thread [0-9.]+; two 1-thread runs at once [0-9.]+ x the throughput of one alone; the threads reach [0-9]+ % of that")
# `sipdem bench --ratio-case CASE --compare threads` runs the case on one thread and on two,
# slices in turn, and checks that both end bit for bit alike.
add_test(NAME cli.bench_compare_threads COMMAND sipdem bench --ratio-case ${PROJECT_SOURCE_DIR}/examples/small_hopper.toml
  --compare threads --set simulation.threads=2 --set particles.count=30 --set simulation.end_time=0.05
  --set output.frame_interval=0 --slice 500)
set_tests_properties(cli.bench_compare_threads PROPERTIES RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "the two runs end bit for bit alike\nwall time per simulated second, 2 threads / 1 thread")
# `--against KEY=VALUE` compares the case with itself plus that override, here a wider
# neighbour skin; it cannot stand beside --compare.
add_test(NAME cli.bench_against COMMAND sh -c
  "out=$($<TARGET_FILE:sipdem> bench --ratio-case ${PROJECT_SOURCE_DIR}/examples/small_hopper.toml \
     --set particles.count=30 --set simulation.end_time=0.05 --set output.frame_interval=0 --set simulation.threads=1 \
     --against simulation.skin=3e-4 --slice 500 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 0 ] &&
   echo \"$out\" | grep -q '^against: the case with --set simulation.skin=3e-4$' &&
   echo \"$out\" | grep -q 'wall time per simulated second, against / case, whole runs, 1 thread(s)' &&
   out=$($<TARGET_FILE:sipdem> bench --ratio-case ${E2E_CASE} --compare threads --against simulation.skin=3e-4 2>&1);
   rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'excludes'")
# `sipdem bench --ratio` times both models in one process, slice by slice in turn, and
# prints the median ratio; a malformed COUNT:THREADS is refused with exit code 2.
add_test(NAME cli.bench_ratio COMMAND sipdem bench --ratio 2000:1 --warmup 20 --steps 10)
set_tests_properties(cli.bench_ratio PROPERTIES
  PASS_REGULAR_EXPRESSION "siphpm / rigid, 2000 particles, 1 thread\\(s\\), slices in turn: median [0-9.]+ \\(slices")
add_test(NAME cli.bench_ratio_refuses COMMAND sh -c
  "out=$($<TARGET_FILE:sipdem> bench --ratio 2000 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'expected COUNT:THREADS'")
# `sipdem bench --ratio-case` runs a case to its end under both models, slices in turn:
# both runs must empty the hopper, and the whole-run and per-phase ratios are printed.
# A --set of the model is refused (exit code 2), as is a --set without --ratio-case.
add_test(NAME cli.bench_ratio_case COMMAND sh -c
  "out=$($<TARGET_FILE:sipdem> bench --ratio-case ${E2E_CASE} --set particles.count=60 --set simulation.threads=1 \
     --slice 500 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 0 ] &&
   echo \"$out\" | grep -q '^rigid: empty at t = [0-9.]* s, 60 of 60 particles discharged' &&
   echo \"$out\" | grep -q '^siphpm: empty at t = [0-9.]* s, 60 of 60 particles discharged' &&
   echo \"$out\" | grep -q '^fill .* [0-9.]*$' && echo \"$out\" | grep -q '^discharge .* [0-9.]*$' &&
   echo \"$out\" | grep -q 'whole runs, 1 thread(s), slices in turn: [0-9.]* (median of [1-9][0-9]* slice pairs'")
add_test(NAME cli.bench_ratio_case_refuses COMMAND sh -c
  "out=$($<TARGET_FILE:sipdem> bench --ratio-case ${E2E_CASE} --set subspheres.model=siphpm 2>&1); rc=$?;
   echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'on a side itself' &&
   out=$($<TARGET_FILE:sipdem> bench --set particles.count=60 2>&1); rc=$?;
   echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'requires --ratio-case' &&
   out=$($<TARGET_FILE:sipdem> bench --ratio-case ${E2E_CASE} --compare threads --set simulation.threads=1 2>&1); rc=$?;
   echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'the case runs on 1 thread'")

# Visual output: a tiny run with frames every 0.05 s, read back with VTK's own readers
# (tests/check_vtk.py, python3-vtk9), then `sipdem render --movie` and ffprobe on the
# movies (tests/check_render.py).
# python3-vtk9 installs VTK for Debian's own interpreter, which a pyenv or venv first on
# PATH would hide; -DSIPDEM_PYTHON=... picks another one that can import vtkmodules.
find_program(SIPDEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(VIZ_DIR ${CMAKE_BINARY_DIR}/viz)
add_test(NAME viz.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${VIZ_DIR})
add_test(NAME viz.run COMMAND sipdem run ${E2E_CASE} --out ${VIZ_DIR} --threads 1
  --set particles.count=60 --set output.frame_interval=0.05)
add_test(NAME viz.check_vtk COMMAND ${SIPDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py ${VIZ_DIR} 60 6 6.5e-6)
add_test(NAME viz.render COMMAND sipdem render ${VIZ_DIR} --colour speed --movie)
add_test(NAME viz.check_render COMMAND ${SIPDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_render.py ${VIZ_DIR})
set_tests_properties(viz.clean PROPERTIES FIXTURES_SETUP viz_clean)
set_tests_properties(viz.run PROPERTIES FIXTURES_SETUP viz FIXTURES_REQUIRED viz_clean)
set_tests_properties(viz.check_vtk PROPERTIES FIXTURES_REQUIRED viz)
set_tests_properties(viz.render PROPERTIES FIXTURES_SETUP viz_render FIXTURES_REQUIRED viz)
set_tests_properties(viz.check_render PROPERTIES FIXTURES_REQUIRED "viz;viz_render")

# Reliability: checkpoints, resume, signals, output safety, the numerical guard. The
# uninterrupted reference run is the fixture `reliability`; the tests kill, resume and
# damage copies of it (test_reliability.cpp).
set(REL_DIR ${CMAKE_BINARY_DIR}/reliability)
add_test(NAME reliability.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${REL_DIR})
add_test(NAME reliability.reference COMMAND sipdem run ${E2E_CASE} --out ${REL_DIR}/reference --threads 1
  --set output.frame_interval=0 --set output.checkpoint_interval=0.05)
set_tests_properties(reliability.clean PROPERTIES FIXTURES_SETUP reliability_clean)
set_tests_properties(reliability.reference PROPERTIES FIXTURES_SETUP reliability FIXTURES_REQUIRED reliability_clean)
add_executable(sipdem_reliability_tests test_reliability.cpp)
target_compile_options(sipdem_reliability_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_reliability_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(sipdem_reliability_tests PRIVATE
  SIPDEM_RELIABILITY_DIR="${REL_DIR}"
  SIPDEM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  SIPDEM_BINARY="$<TARGET_FILE:sipdem>")
add_dependencies(sipdem_reliability_tests sipdem)
gtest_discover_tests(sipdem_reliability_tests DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED reliability LABELS reliability)

# Studies (test_study*.cpp): unit tests of the study library, and the program's bad options
# and resume; then, as CTest fixtures, the quick roundness study reduced to one seed of 150
# particles (24 cases, about a minute on 2 cores), a 2-case study run with --jobs 1 and
# with 2 MPI ranks, whose summaries must agree, a reduced fidelity study, a reduced
# clogging study, the quick profiles study and a reduced flat-silo Beverloo study
# (test_study_e2e.cpp).
add_executable(sipdem_study_tests test_study.cpp test_study_clogging.cpp test_study_fidelity.cpp test_study_progress.cpp
  test_study_profiles.cpp test_study_cli.cpp)
target_compile_options(sipdem_study_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_study_tests PRIVATE sipdem_study GTest::gtest_main)
target_compile_definitions(sipdem_study_tests PRIVATE
  SIPDEM_BINARY="$<TARGET_FILE:sipdem>"
  SIPDEM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  SIPDEM_STUDY_TEST_DIR="${CMAKE_BINARY_DIR}/study_cli")
add_dependencies(sipdem_study_tests sipdem)
gtest_discover_tests(sipdem_study_tests DISCOVERY_TIMEOUT 60)

set(STUDY_DIR ${CMAKE_BINARY_DIR}/study)
set(STUDY_SMALL roundness --preset quick --shapes triangle,circle --angles 70 --repeats 1 --count 100 --no-plots)
add_test(NAME study.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${STUDY_DIR})
add_test(NAME study.quick COMMAND sipdem study roundness --preset quick --repeats 1 --count 150 --jobs 2
  --out ${STUDY_DIR}/quick)
add_test(NAME study.jobs1 COMMAND sipdem study ${STUDY_SMALL} --jobs 1 --out ${STUDY_DIR}/jobs1)
set_tests_properties(study.clean PROPERTIES FIXTURES_SETUP study_clean)
set_tests_properties(study.quick PROPERTIES FIXTURES_SETUP study FIXTURES_REQUIRED study_clean PROCESSORS 2)
set_tests_properties(study.jobs1 PROPERTIES FIXTURES_SETUP study FIXTURES_REQUIRED study_clean)
# The fidelity study reduced to two configurations, a square and a circle, 30 particles:
# 4 cases and 4 probes, under a minute on 2 cores.
add_test(NAME study.fidelity COMMAND sipdem study fidelity --preset quick --configurations paper-rigid,fair
  --shapes square,circle --angles 70 --repeats 1 --count 30 --jobs 2 --out ${STUDY_DIR}/fidelity)
set_tests_properties(study.fidelity PROPERTIES FIXTURES_SETUP study FIXTURES_REQUIRED study_clean PROCESSORS 2)
# The quick clogging study reduced to discs, 80 grains and 2 avalanches per case at 3 and
# 3.5 d_eq: 2 cases, about 15 s of CPU.
add_test(NAME study.clogging COMMAND sipdem study clogging --preset quick --shapes circle --avalanches 2 --jobs 2
  --out ${STUDY_DIR}/clogging)
set_tests_properties(study.clogging PROPERTIES FIXTURES_SETUP study FIXTURES_REQUIRED study_clean PROCESSORS 2)
# The quick profiles study: discs at 5 and 7 d_eq in the refilled flat silo, 500 grains,
# 1.5 s each: 2 cases, about 20 s of CPU.
add_test(NAME study.profiles COMMAND sipdem study profiles --preset quick --jobs 2 --out ${STUDY_DIR}/profiles)
set_tests_properties(study.profiles PROPERTIES FIXTURES_SETUP study FIXTURES_REQUIRED study_clean PROCESSORS 2)
# The Beverloo study in the flat-bottomed silo, reduced to 800 discs through 20 and 30 mm
# (a bed 6 cm high), cut at 2 s once 80 % have left: 2 cases, about 30 s of CPU.
add_test(NAME study.beverloo_flat COMMAND sipdem study beverloo --preset quick --angles 0 --repeats 1 --count 800
  --orifices 0.02,0.03 --set simulation.end_time=2.0 --jobs 2 --no-plots --out ${STUDY_DIR}/beverloo_flat)
set_tests_properties(study.beverloo_flat PROPERTIES FIXTURES_SETUP study FIXTURES_REQUIRED study_clean PROCESSORS 2)
set(STUDY_MPI_DEFINITION "")
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  # CI runs as root; the 2 ranks may outnumber the free cores.
  add_test(NAME study.mpi COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
    $<TARGET_FILE:sipdem> study ${STUDY_SMALL} --out ${STUDY_DIR}/mpi)
  set_tests_properties(study.mpi PROPERTIES FIXTURES_SETUP study FIXTURES_REQUIRED study_clean PROCESSORS 2)
  set(STUDY_MPI_DEFINITION SIPDEM_STUDY_MPI)
endif()
add_executable(sipdem_study_e2e_tests test_study_e2e.cpp)
target_compile_options(sipdem_study_e2e_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_study_e2e_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(sipdem_study_e2e_tests PRIVATE SIPDEM_STUDY_E2E_DIR="${STUDY_DIR}" ${STUDY_MPI_DEFINITION})
gtest_discover_tests(sipdem_study_e2e_tests DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED study)

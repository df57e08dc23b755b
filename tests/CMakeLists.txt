find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests: one executable, explicit source list.
add_executable(sipdem_tests
  test_geometry.cpp
  test_contact_law.cpp
  test_friction.cpp
  test_measures.cpp
  test_case_file.cpp
  test_siphpm.cpp
)
target_compile_options(sipdem_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_tests PRIVATE sipdem_io GTest::gtest_main)
target_compile_definitions(sipdem_tests PRIVATE
  SIPDEM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  SIPDEM_BINARY="$<TARGET_FILE:sipdem>")
add_dependencies(sipdem_tests sipdem)
gtest_discover_tests(sipdem_tests DISCOVERY_TIMEOUT 60)

# End to end: the hopper runs are the setup tests of the CTest fixture `e2e`; each runs
# the program once (one thread unless the run names its own --threads, so parallel ctest
# jobs do not contend), and the checks, which require the fixture, read the files they wrote.
set(E2E_DIR ${CMAKE_BINARY_DIR}/e2e)
set(E2E_CASE ${PROJECT_SOURCE_DIR}/examples/small_hopper.toml)
function(sipdem_e2e_run name)
  set(threads --threads 1)
  if("--threads" IN_LIST ARGN)
    set(threads "")
  endif()
  add_test(NAME e2e.clean.${name} COMMAND ${CMAKE_COMMAND} -E rm -rf ${E2E_DIR}/${name})
  add_test(NAME e2e.run.${name} COMMAND sipdem run ${E2E_CASE} --out ${E2E_DIR}/${name} ${threads} ${ARGN})
  set_tests_properties(e2e.clean.${name} PROPERTIES FIXTURES_SETUP e2e_clean_${name})
  set_tests_properties(e2e.run.${name} PROPERTIES FIXTURES_SETUP e2e FIXTURES_REQUIRED e2e_clean_${name})
endfunction()
sipdem_e2e_run(rigid)
sipdem_e2e_run(siphpm --set subspheres.model=siphpm)
sipdem_e2e_run(siphpm_stiff --set subspheres.model=siphpm --set subspheres.restoring_stiffness=2.0e5)
# The same runs on two threads: results must be bitwise identical (test_end_to_end.cpp).
sipdem_e2e_run(rigid_2threads --threads 2)
sipdem_e2e_run(siphpm_2threads --threads 2 --set subspheres.model=siphpm)

add_executable(sipdem_e2e_tests test_end_to_end.cpp)
target_compile_options(sipdem_e2e_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_e2e_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(sipdem_e2e_tests PRIVATE SIPDEM_E2E_DIR="${E2E_DIR}")
gtest_discover_tests(sipdem_e2e_tests DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED e2e)

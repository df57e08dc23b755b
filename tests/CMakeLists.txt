find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests: one executable, explicit source list.
add_executable(sipdem_tests
  test_geometry.cpp
  test_contact_law.cpp
  test_friction.cpp
  test_measures.cpp
  test_case_file.cpp
  test_end_to_end.cpp
)
target_compile_options(sipdem_tests PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_tests PRIVATE sipdem_io GTest::gtest_main)
target_compile_definitions(sipdem_tests PRIVATE
  SIPDEM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  SIPDEM_BINARY="$<TARGET_FILE:sipdem>")
add_dependencies(sipdem_tests sipdem)
gtest_discover_tests(sipdem_tests DISCOVERY_TIMEOUT 60)

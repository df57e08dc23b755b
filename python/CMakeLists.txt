# The Python module: sipdem/_sipdem (pybind11) beside the package's Python files in
# <build>/python/sipdem, importable with PYTHONPATH=<build>/python.
# The libraries go into a shared object: position-independent, and without semantic
# interposition so GCC still inlines across their functions as in the program.
set_target_properties(sipdem_core sipdem_io sipdem_study PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  foreach(lib sipdem_core sipdem_io sipdem_study)
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endforeach()
endif()

set(SIPDEM_PY_DIR ${CMAKE_BINARY_DIR}/python/sipdem)
pybind11_add_module(_sipdem src/module.cpp src/sim_core.cpp src/views.cpp)
target_compile_options(_sipdem PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(_sipdem PRIVATE sipdem_io)
# The studies run the command-line program (one process per case, as `sipdem study`).
target_compile_definitions(_sipdem PRIVATE SIPDEM_CLI="$<TARGET_FILE:sipdem>")
add_dependencies(_sipdem sipdem)
set_target_properties(_sipdem PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SIPDEM_PY_DIR})
set(SIPDEM_PY_SOURCES)
foreach(f __init__ case simulation progress tables study)
  list(APPEND SIPDEM_PY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sipdem/${f}.py)
endforeach()
add_custom_target(sipdem_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SIPDEM_PY_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SIPDEM_PY_SOURCES} ${PROJECT_SOURCE_DIR}/scripts/study_plots.py
          ${SIPDEM_PY_DIR}
  DEPENDS ${SIPDEM_PY_SOURCES}
  COMMENT "sipdem Python package files")
add_dependencies(_sipdem sipdem_python_files)

if(BUILD_TESTING)
  # pytest, one CTest test per file, with the interpreter the module was built for.
  foreach(name test_cases test_state test_callbacks test_threads test_cli_parity test_study)
    add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
             ${PROJECT_SOURCE_DIR}/tests/python/${name}.py)
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SIPDEM_EXE=$<TARGET_FILE:sipdem>;OMP_NUM_THREADS=1")
  endforeach()
endif()

cmake_minimum_required(VERSION 3.25)
project(sipdem VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SIPDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SIPDEM_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
option(SIPDEM_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; implies SIPDEM_SANITIZE)" OFF)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)        # compressed VTK frames
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # snapshots and heat maps
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)  # their PNG encoding, at a fast zlib level

# Reproducible floating point: no fused multiply-add contraction, so the same source
# gives the same bits whatever the compiler decides to fuse.
set(SIPDEM_FLAGS -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
if(SIPDEM_NATIVE)
  list(APPEND SIPDEM_FLAGS -march=native)
endif()
if(SIPDEM_SANITIZE OR SIPDEM_FUZZ)
  # No recovery: an undefined-behaviour report fails the test instead of scrolling past.
  list(APPEND SIPDEM_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SIPDEM_FUZZ)
  list(APPEND SIPDEM_FLAGS -fsanitize=fuzzer-no-link)  # coverage feedback from the library code
endif()

add_library(sipdem_core
  src/sipdem/geometry/polygon.cpp
  src/sipdem/geometry/simple_polygon.cpp
  src/sipdem/geometry/convex_pieces.cpp
  src/sipdem/geometry/decoration.cpp
  src/sipdem/geometry/spheropolygon.cpp
  src/sipdem/geometry/cover.cpp
  src/sipdem/physics/restitution.cpp
  src/sipdem/physics/contact_forces.cpp
  src/sipdem/physics/spheropolygon_forces.cpp
  src/sipdem/world/world.cpp
  src/sipdem/neighbor/neighbor_list.cpp
  src/sipdem/neighbor/spatial_order.cpp
  src/sipdem/neighbor/work_split.cpp
  src/sipdem/integrate/time_step.cpp
  src/sipdem/integrate/host_integration.cpp
  src/sipdem/integrate/stepper.cpp
  src/sipdem/integrate/siphpm.cpp
  src/sipdem/integrate/siphpm_reference.cpp
  src/sipdem/scenario/hopper_case.cpp
  src/sipdem/scenario/hopper_geometry.cpp
  src/sipdem/scenario/pour.cpp
  src/sipdem/scenario/avalanche_stats.cpp
  src/sipdem/scenario/arch.cpp
  src/sipdem/scenario/clogging.cpp
  src/sipdem/scenario/silo_measures.cpp
  src/sipdem/scenario/hopper_run.cpp
  src/sipdem/scenario/run.cpp
  src/sipdem/scenario/thread_choice.cpp
  src/sipdem/scenario/scenarios.cpp
  src/sipdem/scenario/state_guard.cpp
  src/sipdem/scenario/probe.cpp
  src/sipdem/measure/discharge.cpp
  src/sipdem/measure/bed.cpp
  src/sipdem/measure/mixing.cpp
  src/sipdem/measure/outline.cpp
  src/sipdem/measure/fields.cpp
  src/sipdem/measure/coordination.cpp
  src/sipdem/measure/contact_network.cpp
  src/sipdem/measure/fingerprint.cpp
  src/sipdem/measure/outlet_profile.cpp
  src/sipdem/measure/heap.cpp
)
target_include_directories(sipdem_core PUBLIC src)
# GCC's SLP vectorizer packs the contact stage's scalar pair arithmetic into two-lane
# operations with shuffles and keeps scalar copies of the same loads for the touching
# branch, so the stage does more work with it; the results are the same bits without.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/sipdem/physics/contact_forces.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
target_compile_options(sipdem_core PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt)

add_library(sipdem_io
  src/sipdem/io/case_file.cpp
  src/sipdem/io/avalanche_table.cpp
  src/sipdem/io/avalanche_plots.cpp
  src/sipdem/io/svg_plot.cpp
  src/sipdem/io/outlet_table.cpp
  src/sipdem/io/output_files.cpp
  src/sipdem/io/summary.cpp
  src/sipdem/io/progress.cpp
  src/sipdem/io/byte_codec.cpp
  src/sipdem/io/checkpoint.cpp
  src/sipdem/io/checkpoint_files.cpp
  src/sipdem/io/output_dir.cpp
  src/sipdem/io/vtk_format.cpp
  src/sipdem/io/snapshot.cpp
  src/sipdem/io/frame_output.cpp
  src/sipdem/io/lammps_data.cpp
  src/sipdem/io/run_outputs.cpp
)
target_compile_options(sipdem_io PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_io PUBLIC sipdem_core tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_link_libraries(sipdem_io PRIVATE ZLIB::ZLIB PkgConfig::CAIRO PkgConfig::PNG)

add_executable(sipdem
  apps/sipdem/main.cpp
  apps/sipdem/cmd_run.cpp
  apps/sipdem/cmd_check.cpp
  apps/sipdem/cmd_bench.cpp
  apps/sipdem/bench_run_ratio.cpp
  apps/sipdem/stop_signals.cpp
  apps/sipdem/run_checkpoints.cpp
  apps/sipdem/cmd_render.cpp
  apps/sipdem/cmd_probe.cpp
)
target_compile_options(sipdem PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem PRIVATE sipdem_io CLI11::CLI11)

# sipdem study: plans, aggregation and Beverloo fits as a plain library, and the
# subcommand that runs the cases as child processes and calls the plot script.
add_library(sipdem_study
  src/sipdem/study/study_plan.cpp
  src/sipdem/study/study_results.cpp
  src/sipdem/study/study_progress.cpp
  src/sipdem/study/fidelity.cpp
  src/sipdem/study/beverloo.cpp
  src/sipdem/study/beverloo_summary.cpp
  src/sipdem/study/line_fit.cpp
  src/sipdem/study/clogging_fits.cpp
  src/sipdem/study/clogging_study.cpp
  src/sipdem/study/profiles_study.cpp
)
target_include_directories(sipdem_study PUBLIC src)
target_compile_options(sipdem_study PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_study PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
target_sources(sipdem PRIVATE
  apps/sipdem/cmd_study.cpp
  apps/sipdem/study_driver.cpp
  apps/sipdem/study_processes.cpp
  apps/sipdem/study_ranks.cpp
)
target_link_libraries(sipdem PRIVATE sipdem_study)
# The plots need matplotlib, which Debian's python3-matplotlib gives /usr/bin/python3 (a
# python3 earlier in PATH, e.g. pyenv's, may lack it). $SIPDEM_PYTHON overrides at run time.
if(EXISTS /usr/bin/python3)
  set(SIPDEM_PYTHON_DEFAULT /usr/bin/python3)
else()
  set(SIPDEM_PYTHON_DEFAULT python3)
endif()
set(SIPDEM_PYTHON ${SIPDEM_PYTHON_DEFAULT} CACHE STRING "Python with matplotlib for the study plots")
target_compile_definitions(sipdem PRIVATE SIPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SIPDEM_PYTHON="${SIPDEM_PYTHON}")
# MPI is optional: with it, `mpirun -np K sipdem study ...` spreads the cases over the ranks.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(sipdem PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sipdem PRIVATE SIPDEM_HAVE_MPI)
endif()
install(TARGETS sipdem)
install(FILES scripts/study_plots.py DESTINATION share/sipdem)

if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  # Micro-benchmarks of the hot kernels (Google Benchmark); `sipdem bench` measures whole runs.
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(sipdem_micro bench/micro_kernels.cpp)
    target_compile_options(sipdem_micro PRIVATE ${SIPDEM_FLAGS})
    target_link_libraries(sipdem_micro PRIVATE sipdem_core benchmark::benchmark)
  endif()
endif()
if(SIPDEM_FUZZ)
  add_subdirectory(fuzz)
endif()

# The Python module (python/): on when pybind11 and a Python with NumPy are found. A
# python3 earlier in PATH (pyenv's, say) may lack NumPy; Debian's /usr/bin/python3 is
# preferred then. Pass -DPython3_EXECUTABLE to choose another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import numpy" RESULT_VARIABLE SIPDEM_SYSTEM_NUMPY
                  OUTPUT_QUIET ERROR_QUIET)
  if(SIPDEM_SYSTEM_NUMPY EQUAL 0)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
include(CMakeDependentOption)
cmake_dependent_option(SIPDEM_PYTHON_MODULE "Build the Python module sipdem (pybind11)" ON
                       "Python3_FOUND;pybind11_FOUND" OFF)
if(SIPDEM_PYTHON_MODULE)
  add_subdirectory(python)
endif()

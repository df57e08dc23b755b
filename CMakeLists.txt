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

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Reproducible floating point: no fused multiply-add contraction, so the same source
# gives the same bits whatever the compiler decides to fuse.
set(SIPDEM_FLAGS -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
if(SIPDEM_NATIVE)
  list(APPEND SIPDEM_FLAGS -march=native)
endif()
if(SIPDEM_SANITIZE)
  list(APPEND SIPDEM_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_library(sipdem_core
  src/sipdem/geometry/polygon.cpp
  src/sipdem/geometry/decoration.cpp
  src/sipdem/physics/restitution.cpp
  src/sipdem/physics/contact_forces.cpp
  src/sipdem/world/world.cpp
  src/sipdem/neighbor/neighbor_list.cpp
  src/sipdem/integrate/time_step.cpp
  src/sipdem/integrate/host_integration.cpp
  src/sipdem/integrate/stepper.cpp
  src/sipdem/integrate/siphpm.cpp
  src/sipdem/scenario/hopper_case.cpp
  src/sipdem/scenario/hopper_geometry.cpp
  src/sipdem/scenario/pour.cpp
  src/sipdem/scenario/hopper_run.cpp
  src/sipdem/measure/discharge.cpp
  src/sipdem/measure/bed.cpp
)
target_include_directories(sipdem_core PUBLIC src)
target_compile_options(sipdem_core PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt)

add_library(sipdem_io
  src/sipdem/io/case_file.cpp
  src/sipdem/io/output_files.cpp
  src/sipdem/io/summary.cpp
  src/sipdem/io/progress.cpp
)
target_compile_options(sipdem_io PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem_io PUBLIC sipdem_core tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

add_executable(sipdem
  apps/sipdem/main.cpp
  apps/sipdem/cmd_run.cpp
  apps/sipdem/cmd_check.cpp
)
target_compile_options(sipdem PRIVATE ${SIPDEM_FLAGS})
target_link_libraries(sipdem PRIVATE sipdem_io CLI11::CLI11)

if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()

# libFuzzer targets (clang only): the case-file loader and the checkpoint reader, with
# AddressSanitizer and UndefinedBehaviorSanitizer. Run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SIPDEM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
foreach(target fuzz_case_file fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE ${SIPDEM_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE sipdem_io)
endforeach()

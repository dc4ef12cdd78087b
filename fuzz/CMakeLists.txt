# One libFuzzer binary per reader of outside bytes (fuzz/readers.h; docs/reliability.md,
# scripts/fuzz.sh). scripts/fuzz.sh compiles the whole build with
# -fsanitize=fuzzer-no-link,address,undefined; the binaries add libFuzzer's main. The readers are a
# library of their own, shared with the regression test of the findings (tests/fuzz/).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CEC_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz.sh), found ${CMAKE_CXX_COMPILER_ID}")
endif()
foreach(reader json config overrides episode_store robomimic checkpoint policy)
  add_executable(fuzz_${reader} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_target.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE CEC_FUZZ_READER="${reader}")
  target_link_libraries(fuzz_${reader} PRIVATE cec_fuzz_readers)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_precompile_headers(fuzz_${reader} REUSE_FROM cec_pch)
endforeach()

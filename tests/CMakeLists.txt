# Catch2 test binaries, one per area, mirroring the source folders.
include(Catch)
configure_file(test_paths.h.in ${CMAKE_BINARY_DIR}/tests/test_paths.h @ONLY)
add_library(cec_test_main OBJECT main.cpp)
target_link_libraries(cec_test_main PUBLIC cec_core Catch2::Catch2)
target_precompile_headers(cec_test_main REUSE_FROM cec_pch)

# The CLI with one method registered from outside the library (tests/toy_method/: its folder and
# its CEC_REGISTER_METHOD line), as a researcher adds one; run by tests/baselines/test_toy_method.cpp.
file(GLOB CEC_TOY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/toy_method/*.cpp)
add_executable(cec-toy $<TARGET_OBJECTS:cec_cli> ${CEC_TOY_SOURCES})
target_link_libraries(cec-toy PRIVATE cec_experiment)
target_precompile_headers(cec-toy REUSE_FROM cec_pch)

cec_test(core      cec_core)
cec_test(config    cec_config)
cec_test(io        cec_io)
cec_test(models    cec_models)
cec_test(envs      cec_envs)
cec_test(curricula cec_curricula)
cec_test(data      cec_data)
cec_test(train     cec_train)
cec_test(rl        cec_rl)
cec_test(eval      cec_eval cec_config)
cec_test(export    cec_export cec_eval)
cec_test(baselines cec_baselines cec_config)
cec_test(dist      cec_config)
cec_test(experiment cec_experiment)
cec_test(fuzz      cec_fuzz_readers)

# The reproduction scripts end to end at --scale smoke (tests/reproduce/smoke_test.sh).
add_test(NAME reproduce:smoke COMMAND bash ${CMAKE_SOURCE_DIR}/tests/reproduce/smoke_test.sh ${CMAKE_BINARY_DIR}/cec
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# COST: started first under `ctest -j`, beside the short tests, instead of alone at the end.
set_tests_properties(reproduce:smoke PROPERTIES TIMEOUT 900 COST 100000)

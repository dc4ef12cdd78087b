# cec_library(NAME DIR DEPS... [INCLUDES dirs...]): a library from every .cpp under DIR
# (recursively, except DIR/runner), linking DEPS publicly; an INTERFACE library while DIR has no
# sources yet.
function(cec_library name dir)
  cmake_parse_arguments(ARG "" "" "INCLUDES" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX "/runner/")
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR} ${ARG_INCLUDES})
    target_link_libraries(${name} PUBLIC ${ARG_UNPARSED_ARGUMENTS})
    target_precompile_headers(${name} REUSE_FROM cec_pch)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR} ${ARG_INCLUDES})
    target_link_libraries(${name} INTERFACE ${ARG_UNPARSED_ARGUMENTS})
  endif()
endfunction()

# cec_test(AREA DEPS...): one Catch2 binary test_AREA from tests/AREA/*.cpp, registered with CTest.
function(cec_test area)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${area}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${area} ${srcs} $<TARGET_OBJECTS:cec_test_main>)
  target_link_libraries(test_${area} PRIVATE ${ARGN} Catch2::Catch2)
  target_include_directories(test_${area} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_BINARY_DIR}/tests)
  target_precompile_headers(test_${area} REUSE_FROM cec_pch)
  # A check that could not run prints "CEC-SKIPPED" (tests/skip.h): CTest reports it as skipped.
  # -w NoTests: a CTest entry whose name matches no test case fails instead of passing with
  # nothing run (a title with ';' was cut there by CMake's list splitting: 33 tests ran nothing).
  # TIMEOUT 600: no test case takes near that; a hang (a corrupted heap once hung in malloc for
  # CTest's default 1500 s) fails in 10 minutes, not 25.
  catch_discover_tests(test_${area} TEST_PREFIX "${area}:" DISCOVERY_MODE PRE_TEST
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                       EXTRA_ARGS -w NoTests
                       PROPERTIES SKIP_REGULAR_EXPRESSION "CEC-SKIPPED" TIMEOUT 600)
endfunction()

# One build for the whole framework: a library target per folder (cec/ split per subfolder),
# the `cec` CLI, the standalone policy runner and the Catch2 test binaries.
cmake_minimum_required(VERSION 3.18)
project(cec LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Unity builds: every library, the CLI and each test binary compile as one translation unit per
# target (CMake's UNITY_BUILD, batch = the whole target), which instantiates LibTorch's templates
# once per target instead of once per file: docs/building.md has the measured build times.
# -DCEC_UNITY_BUILD=OFF compiles file by file (e.g. to check that every file includes what it uses).
option(CEC_UNITY_BUILD "Compile each target as one unity translation unit" ON)
set(CMAKE_UNITY_BUILD ${CEC_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Torch REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Catch2 REQUIRED)
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
if(NOT Protobuf_PROTOC_EXECUTABLE)
  message(FATAL_ERROR "protoc not found: install protobuf-compiler (scripts/setup.sh)")
endif()
find_library(MUJOCO_LIB NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE mujoco/mujoco.h REQUIRED)
find_library(OSMESA_LIB NAMES OSMesa REQUIRED)
find_library(GLOO_LIB NAMES gloo REQUIRED)

include(cmake/CecTargets.cmake)
# The version string's one source is project() above: cec_version.h (read by cec/core/version.cpp
# only) is generated from it.
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/cec_version.h @ONLY)

# Precompiled headers are built once in this object library and reused by every target.
add_library(cec_pch OBJECT cmake/pch.cpp)
target_link_libraries(cec_pch PUBLIC ${TORCH_LIBRARIES} spdlog::spdlog)
target_precompile_headers(cec_pch PUBLIC cmake/pch.h)

cec_library(cec_core     cec/core    ${TORCH_LIBRARIES} yaml-cpp spdlog::spdlog Threads::Threads protobuf::libprotobuf ZLIB::ZLIB)
# TensorBoard's Event messages (cec/core/tensorboard_event.proto) as C++, generated at build time
# into build/proto/cec/core/; only cec/core/tensorboard.cpp includes them. The full libprotobuf:
# LibTorch loads it already, and lite code runs on it.
protobuf_generate(TARGET cec_core LANGUAGE cpp PROTOS ${CMAKE_SOURCE_DIR}/cec/core/tensorboard_event.proto
                  IMPORT_DIRS ${CMAKE_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_BINARY_DIR}/proto)
target_include_directories(cec_core PRIVATE ${CMAKE_BINARY_DIR}/proto ${CMAKE_BINARY_DIR}/generated)
set_source_files_properties(${CMAKE_BINARY_DIR}/proto/cec/core/tensorboard_event.pb.cc PROPERTIES
                            SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)
cec_library(cec_dist     cec/dist    cec_core ${GLOO_LIB})
cec_library(cec_io       cec/io      cec_core ${HDF5_C_LIBRARIES} INCLUDES ${HDF5_C_INCLUDE_DIRS})
cec_library(cec_models   models      cec_core)
cec_library(cec_envs     envs        cec_core ${OpenCV_LIBS} Eigen3::Eigen ${MUJOCO_LIB} ${OSMESA_LIB}
            INCLUDES ${MUJOCO_INCLUDE} ${OpenCV_INCLUDE_DIRS})
cec_library(cec_curricula curricula  cec_io)
cec_library(cec_data     cec/data    cec_curricula cec_io nlohmann_json::nlohmann_json)
cec_library(cec_train    cec/train   cec_models cec_data cec_dist)
cec_library(cec_rl       cec/rl      cec_models cec_envs cec_io cec_train)
cec_library(cec_eval     cec/eval    cec_models cec_envs cec_train cec_data cec_rl nlohmann_json::nlohmann_json)
cec_library(cec_export   cec/export  cec_models)
cec_library(cec_baselines cec/baselines cec_models cec_data cec_train cec_eval cec_export)
cec_library(cec_config   cec/config  yaml-cpp cec_train cec_rl cec_eval cec_export cec_envs cec_curricula
            cec_baselines)
cec_library(cec_experiment cec/experiment cec_config)

# The commands as objects (each registers itself with CEC_COMMAND), linked whole into `cec` and
# into the test binary cec-toy (tests/CMakeLists.txt: the CLI with a method registered from outside).
file(GLOB CEC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cec/cli/*.cpp)
add_library(cec_cli OBJECT ${CEC_CLI_SOURCES})
target_link_libraries(cec_cli PUBLIC cec_experiment)
target_precompile_headers(cec_cli REUSE_FROM cec_pch)
add_executable(cec $<TARGET_OBJECTS:cec_cli>)
target_link_libraries(cec PRIVATE cec_experiment)

file(GLOB CEC_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cec/export/runner/*.cpp)
if(CEC_RUNNER_SOURCES)
  add_executable(cec-run-policy ${CEC_RUNNER_SOURCES})
  target_link_libraries(cec-run-policy PRIVATE cec_envs cec_core ${TORCH_LIBRARIES})
  target_precompile_headers(cec-run-policy REUSE_FROM cec_pch)
endif()

# Every reader of outside bytes as the fuzz targets and the findings' regression test feed them
# (fuzz/readers.h); the libFuzzer targets themselves (fuzz/, scripts/fuzz.sh) need clang.
add_library(cec_fuzz_readers STATIC fuzz/readers.cpp fuzz/fuzz_util.cpp cec/export/runner/policy_file.cpp)
target_link_libraries(cec_fuzz_readers PUBLIC cec_config ${HDF5_C_LIBRARIES})
target_include_directories(cec_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR}/fuzz ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(cec_fuzz_readers PRIVATE CEC_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_precompile_headers(cec_fuzz_readers REUSE_FROM cec_pch)
option(CEC_FUZZ "Build the libFuzzer targets under fuzz/ (needs clang; see scripts/fuzz.sh)" OFF)
if(CEC_FUZZ)
  add_subdirectory(fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

cmake_minimum_required(VERSION 3.25)
project(roughride VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(NLopt REQUIRED)

# KissFFT: header-only C++ template (kissfft.hh) used in double precision.
find_path(KISSFFT_INCLUDE_DIR kissfft.hh PATH_SUFFIXES kissfft REQUIRED)

# SUNDIALS CVODE (BDF) for the implicit solver. Linked by library name:
# Debian's SUNDIALSConfig.cmake drags in MPI/PETSc discovery we do not need.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
foreach(lib sundials_cvode sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense)
  find_library(${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUNDIALS_LIBRARIES ${${lib}_LIBRARY})
endforeach()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizers (`make test-sanitize`, docs/robustness.md): AddressSanitizer and
# UndefinedBehaviorSanitizer on everything built here; any UB aborts.
option(ROUGHRIDE_SANITIZE "Build with ASan + UBSan (-fno-sanitize-recover)" OFF)
# libFuzzer harnesses in fuzz/ (`make fuzz`; needs clang).
option(ROUGHRIDE_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only)" OFF)
if(ROUGHRIDE_SANITIZE OR ROUGHRIDE_FUZZ)
  set(ROUGHRIDE_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${ROUGHRIDE_SAN_FLAGS})
  add_link_options(${ROUGHRIDE_SAN_FLAGS})
endif()
if(ROUGHRIDE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROUGHRIDE_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Built-in models: every models/*.yaml is embedded in the binary.
file(GLOB BUILTIN_MODEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models/*.yaml)
set(BUILTIN_MODELS_CPP ${CMAKE_BINARY_DIR}/generated/builtin_models.cpp)
add_custom_command(
  OUTPUT ${BUILTIN_MODELS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${BUILTIN_MODELS_CPP} -DMODEL_DIR=${CMAKE_SOURCE_DIR}/models
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_models.cmake
  DEPENDS ${BUILTIN_MODEL_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_models.cmake
  COMMENT "Embedding built-in models")

file(GLOB_RECURSE ROUGHRIDE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/roughride/*.cpp)
add_library(roughride_lib STATIC ${ROUGHRIDE_SOURCES} ${BUILTIN_MODELS_CPP})
target_include_directories(roughride_lib
  PUBLIC ${CMAKE_SOURCE_DIR}/include
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${KISSFFT_INCLUDE_DIR} ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(roughride_lib
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp muparser::muparser NLopt::nlopt ${SUNDIALS_LIBRARIES})
set_target_properties(roughride_lib PROPERTIES OUTPUT_NAME roughride)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/cli/*.cpp)
add_executable(roughride ${CLI_SOURCES})
target_link_libraries(roughride PRIVATE roughride_lib CLI11::CLI11)
set_target_properties(roughride PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

enable_testing()
include(GoogleTest)
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
add_executable(roughride_tests ${TEST_SOURCES})
target_include_directories(roughride_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(roughride_tests PRIVATE roughride_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(roughride_tests PRIVATE
  ROUGHRIDE_BIN="$<TARGET_FILE:roughride>"
  ROUGHRIDE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ROUGHRIDE_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
add_dependencies(roughride_tests roughride)
gtest_discover_tests(roughride_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(ROUGHRIDE_FUZZ)
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(src ${FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/fuzz)
    target_link_libraries(${name} PRIVATE roughride_lib)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
endif()

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
if(BENCH_SOURCES)
  add_executable(roughride_bench ${BENCH_SOURCES})
  target_link_libraries(roughride_bench PRIVATE roughride_lib benchmark::benchmark benchmark::benchmark_main)
  set_target_properties(roughride_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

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

# Unity builds: the library's, the command line's and the bindings' sources
# are compiled in batches of 8, so that the templates they share (Eigen, fmt,
# CLI11, pybind11) are instantiated and optimised once a batch, not once a
# file, and the build (most of `make test`'s time) is shorter. A helper in an
# anonymous namespace must therefore have a name no other file of its target
# uses: the same signature twice is a compile error, but an overload from
# another file could be chosen without one. The tests are compiled one file
# at a time: their helpers share names (kG, run, temp_dir) file by file.
option(ROUGHRIDE_UNITY_BUILD "Compile the library, CLI and bindings in unity batches" ON)
function(roughride_unity target)
  if(ROUGHRIDE_UNITY_BUILD)
    # -Wno-subobject-linkage: a class of one .cpp holding a type of its anonymous
    # namespace is fine; GCC warns only because the batch includes the .cpp.
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANG_AND_ID:CXX,GNU>:-Wno-subobject-linkage>)
  endif()
endfunction()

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
# Position-independent so that the Python extension module (python/) can link it.
set_target_properties(roughride_lib PROPERTIES OUTPUT_NAME roughride POSITION_INDEPENDENT_CODE ON)
roughride_unity(roughride_lib)
# The embedded models are one large file of text: compiled on its own, beside the batches.
set_source_files_properties(${BUILTIN_MODELS_CPP} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The hot paths of a run (forces, stepping, the per-sample accumulators) are
# compiled on their own as well: in a batch, GCC's inlining budget is shared
# with the batch's other code, and a 100 km impact ran 3 % slower.
set(ROUGHRIDE_HOT_SOURCES solve/forces.cpp solve/motion.cpp solve/step_exact.cpp solve/simulate.cpp
    assess/fatigue.cpp assess/tire_loads.cpp study/impact.cpp study/impact_parts.cpp)
list(TRANSFORM ROUGHRIDE_HOT_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/src/roughride/)
set_source_files_properties(${ROUGHRIDE_HOT_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/cli/*.cpp)
add_executable(roughride ${CLI_SOURCES})
target_link_libraries(roughride PRIVATE roughride_lib CLI11::CLI11)
roughride_unity(roughride)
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
# Every test file parses GoogleTest and most parse Eigen: parsed once, not
# 104 times (the suite's build is most of `make test`'s time).
target_precompile_headers(roughride_tests PRIVATE <gtest/gtest.h> <Eigen/Dense> <fmt/format.h> <string> <vector>)
# The tests' own code is checks and set-up (the work is the library's, built with -O3): -O1 compiles it
# in a fifth less time and the suite runs as fast.
target_compile_options(roughride_tests PRIVATE $<$<CONFIG:Release>:-O1>)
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

# ---- Python package (python/, docs/python.md) --------------------------------
# roughride._core (pybind11) beside python/roughride/*.py in build/python/roughride;
# importable with PYTHONPATH=build/python. Debian's numpy, pytest and pybind11 live
# under /usr/bin/python3 (not a pyenv or venv python that may be first on PATH):
# it is the default interpreter, overridable with -DPython3_EXECUTABLE=....
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the roughride Python package")
endif()
set(ROUGHRIDE_PYTHON_DEFAULT OFF)
if(NOT ROUGHRIDE_SANITIZE AND NOT ROUGHRIDE_FUZZ)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
    if(pybind11_FOUND)
      set(ROUGHRIDE_PYTHON_DEFAULT ON)
    endif()
  endif()
endif()
option(ROUGHRIDE_PYTHON "Build the Python package (needs pybind11 and Python 3 headers)" ${ROUGHRIDE_PYTHON_DEFAULT})
if(ROUGHRIDE_PYTHON AND NOT ROUGHRIDE_PYTHON_DEFAULT)
  find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
endif()
if(NOT ROUGHRIDE_PYTHON)
  message(STATUS "roughride: Python package not built (pybind11-dev and python3-dev not found, or a sanitizer/fuzz "
                 "build); scripts/install-deps.sh installs them")
else()
  message(STATUS "roughride: Python package for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
  set(ROUGHRIDE_PY_DIR ${CMAKE_BINARY_DIR}/python/roughride)
  file(GLOB PY_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/src/*.cpp)
  # NO_EXTRAS: no link-time optimisation of the bindings (they only call into the library, which is built
  # without it): a serial LTO link cost a quarter of a minute of every clean build.
  pybind11_add_module(roughride_python MODULE NO_EXTRAS ${PY_BINDING_SOURCES})
  target_include_directories(roughride_python PRIVATE ${CMAKE_SOURCE_DIR}/python/src)
  target_link_libraries(roughride_python PRIVATE roughride_lib)
  # The bindings are glue (argument conversion, then a call into the library, which keeps -O3): -O1
  # compiles pybind11's templates in about half the time.
  target_compile_options(roughride_python PRIVATE $<$<CONFIG:Release>:-O1>)
  roughride_unity(roughride_python)
  set_target_properties(roughride_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${ROUGHRIDE_PY_DIR})
  file(GLOB PY_PACKAGE_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/roughride/*.py
       ${CMAKE_SOURCE_DIR}/python/roughride/*.pyi ${CMAKE_SOURCE_DIR}/python/roughride/py.typed)
  add_custom_target(roughride_python_files ALL
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ROUGHRIDE_PY_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PY_PACKAGE_FILES} ${ROUGHRIDE_PY_DIR}
    DEPENDS ${PY_PACKAGE_FILES}
    COMMENT "Python package files into ${ROUGHRIDE_PY_DIR}")
  add_dependencies(roughride_python roughride_python_files)

  # `make install` / `cmake --install build [--prefix P]`: the package into the
  # interpreter's site-packages under the prefix, as a path relative to it
  # (Debian's python3 and the default /usr/local: /usr/local/lib/python3.X/dist-packages).
  if(NOT DEFINED ROUGHRIDE_PYTHON_INSTALL_DIR)
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
              "import sysconfig; n = sysconfig.get_scheme_names(); s = 'posix_local' if 'posix_local' in n else 'posix_prefix'; p = sysconfig.get_path('platlib', s, vars={'platbase': '', 'base': ''}).lstrip('/'); print(p[len('local/'):] if s == 'posix_local' and p.startswith('local/') else p)"
      OUTPUT_VARIABLE _rr_site OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(ROUGHRIDE_PYTHON_INSTALL_DIR ${_rr_site} CACHE STRING
        "Where `make install` puts the roughride Python package, relative to CMAKE_INSTALL_PREFIX")
  endif()
  install(TARGETS roughride_python LIBRARY DESTINATION ${ROUGHRIDE_PYTHON_INSTALL_DIR}/roughride COMPONENT python)
  install(FILES ${PY_PACKAGE_FILES} DESTINATION ${ROUGHRIDE_PYTHON_INSTALL_DIR}/roughride COMPONENT python)

  # pytest (python/tests): the package against the CLI, run by `make test`.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE _rr_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_rr_pytest EQUAL 0)
    # The longest test: started first (COST), beside the C++ tests.
    add_test(NAME python.pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(python.pytest PROPERTIES TIMEOUT 600 COST 1000
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ROUGHRIDE_BIN=$<TARGET_FILE:roughride>;ROUGHRIDE_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
    # docs/validation.md is current: its fast comparisons recomputed, the
    # slow ones' inputs fingerprinted (scripts/validate.py --check).
    add_test(NAME docs.validation_current
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/validate.py --check --roughride $<TARGET_FILE:roughride>
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    # The include arrows point one way (docs/architecture.md).
    add_test(NAME architecture.layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_layers.py)
    set_tests_properties(docs.validation_current PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  else()
    message(STATUS "roughride: python3-pytest not found for ${Python3_EXECUTABLE}: the Python tests are not registered")
  endif()
endif()

# The CLI's `plot` verb and --html reports run the Python package
# (apps/cli/python_module.cpp): the interpreter it was built for and where the
# package lies, the build tree's first.
set(_rr_py_exe python3)
set(_rr_py_build "")
set(_rr_py_install "")
if(ROUGHRIDE_PYTHON)
  set(_rr_py_exe ${Python3_EXECUTABLE})
  set(_rr_py_build ${CMAKE_BINARY_DIR}/python)
  set(_rr_py_install ${CMAKE_INSTALL_PREFIX}/${ROUGHRIDE_PYTHON_INSTALL_DIR})
endif()
set_source_files_properties(${CMAKE_SOURCE_DIR}/apps/cli/python_module.cpp PROPERTIES COMPILE_DEFINITIONS
  "ROUGHRIDE_PYTHON_EXECUTABLE=\"${_rr_py_exe}\";ROUGHRIDE_BUILD_PYTHON_DIR=\"${_rr_py_build}\";ROUGHRIDE_INSTALL_PYTHON_DIR=\"${_rr_py_install}\"")

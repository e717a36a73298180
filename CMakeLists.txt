cmake_minimum_required(VERSION 3.18)
project(granular_rods VERSION 0.1.0 LANGUAGES C CXX)

# Granular materials interacting with thin flexible rods (Gay Neto & Campello 2016).
# psy: DEM engine; giraffe: rod FEM solver and host executable; coupling: Sect. 5 scheme.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")

add_compile_options(-Wall -Wextra -Wpedantic)
# Off by default so binaries run on any x86-64; benchmarks may turn it on (and say so).
option(GRANULAR_RODS_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
if(GRANULAR_RODS_NATIVE)
  add_compile_options(-march=native)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer build of the libraries and their tests
# (scripts/run-sanitized-tests.sh, CTest label `sanitize`); any finding fails the test.
option(GRANULAR_RODS_SANITIZE "Build with -fsanitize=address,undefined (tests labelled sanitize)" OFF)
if(GRANULAR_RODS_SANITIZE)
  # -O1 -g1 (line tables for the reports): 2.3x less compile time than -O2 -g (giraffe/src/solver.cpp
  # 13.5 s vs 31 s); placed after the build type's flags, so they win.
  # float-cast-overflow: GCC's "undefined" leaves it out (a double beyond an int's range cast to
  # int is undefined behaviour all the same).
  add_compile_options(-O1 -g1 -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  # GCC 12 reports false -Wmaybe-uninitialized in libstdc++'s <regex> (Catch2) under ASan.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# MPI domain decomposition of psy (psy/include/psy/domain/): on when an MPI is found (Debian's
# openmpi-bin and libopenmpi-dev, scripts/setup.sh); without it the executables are serial.
option(GRANULAR_RODS_MPI "Build psy's MPI domain decomposition when MPI is found" ON)
if(GRANULAR_RODS_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: psy and giraffe are built without domain decomposition")
    set(GRANULAR_RODS_MPI OFF)
  endif()
endif()
# SuiteSparse 5 on Debian 12 ships neither CMake configs nor pkg-config files.
find_path(SUITESPARSE_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib umfpack klu cholmod amd colamd btf suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
add_library(SuiteSparse::all INTERFACE IMPORTED)
target_include_directories(SuiteSparse::all INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(SuiteSparse::all INTERFACE ${SUITESPARSE_LIBRARIES})

# Code version for result files and --version: `git describe`, re-read at every build.
add_custom_target(code_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/code_version.hpp
          -P ${CMAKE_SOURCE_DIR}/scripts/code_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/code_version.hpp)

# The Python module granular_rods (python/README.md), built whenever pybind11 is found, for
# Debian's Python (its numpy and pytest). Not in the sanitizer build (a plain Python cannot load
# it). The libraries it links are then position-independent; -fno-semantic-interposition keeps
# their calls within a file as direct (and inlinable) as without.
set(GRANULAR_RODS_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python granular_rods is built for")
if(NOT GRANULAR_RODS_SANITIZE)
  set(Python_EXECUTABLE ${GRANULAR_RODS_PYTHON})
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

add_subdirectory(psy)
add_subdirectory(giraffe)
add_subdirectory(coupling)
if(pybind11_FOUND)
  add_subdirectory(python)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

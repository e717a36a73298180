# giraffe: the rod FEM solver (library), its benchmark and the README's example of it used alone.
file(GLOB GIRAFFE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(giraffe STATIC ${GIRAFFE_SOURCES})
target_include_directories(giraffe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(giraffe PUBLIC Eigen3::Eigen PRIVATE SuiteSparse::all OpenMP::OpenMP_CXX)

# Benchmark of the rod Newton iteration (scripts/bench_rod_newton.sh); never a CI gate.
add_executable(bench_rod_newton bench/bench_rod_newton.cpp)
set_target_properties(bench_rod_newton PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(bench_rod_newton PRIVATE giraffe OpenMP::OpenMP_CXX)

# The README's example of giraffe used alone (run by tests/cli/test_examples.py).
add_executable(example_cantilever examples/cantilever.cpp)
set_target_properties(example_cantilever PROPERTIES OUTPUT_NAME cantilever
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/examples)
target_link_libraries(example_cantilever PRIVATE giraffe)

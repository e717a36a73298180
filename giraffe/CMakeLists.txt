# giraffe: the rod FEM solver (library) and the host executable that runs any case.
file(GLOB GIRAFFE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(giraffe STATIC ${GIRAFFE_SOURCES})
target_include_directories(giraffe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(giraffe PUBLIC common Eigen3::Eigen PRIVATE SuiteSparse::all OpenMP::OpenMP_CXX)

add_executable(giraffe_exe app/main.cpp)
set_target_properties(giraffe_exe PROPERTIES OUTPUT_NAME giraffe RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(giraffe_exe PRIVATE coupling)

# Benchmark of the rod Newton iteration (scripts/bench_rod_newton.sh); never a CI gate.
add_executable(bench_rod_newton bench/bench_rod_newton.cpp)
set_target_properties(bench_rod_newton PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(bench_rod_newton PRIVATE giraffe OpenMP::OpenMP_CXX)

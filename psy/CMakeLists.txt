# psy: the DEM engine (library) and the README's example of it used alone.
file(GLOB PSY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The decomposition's plain parts (slabs, grain records) need no MPI: they are psy's and tested
# without it.
add_library(psy STATIC ${PSY_SOURCES} src/domain/slabs.cpp src/domain/grain_pack.cpp)
target_include_directories(psy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(psy PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# Safe here: psy never reads errno nor enables floating-point traps. They let the compiler
# inline sqrt and turn selects of computed values into vector blends. No FMA contraction: the
# contact kernel's clones for wider instruction sets (contact_batch.hpp) and the generic code
# then give the same bits.
target_compile_options(psy PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
# Eigen's own SSE code for 3-vectors hides the contact loop from the auto-vectoriser; there
# every Vec3 is plain scalars that the loop vectorises across contacts.
set_source_files_properties(src/contact_batch.cpp PROPERTIES COMPILE_DEFINITIONS EIGEN_DONT_VECTORIZE)

# psy on MPI ranks (include/psy/domain/distributed_world.hpp), with GRANULAR_RODS_MPI.
if(GRANULAR_RODS_MPI)
  add_library(psy_mpi STATIC src/domain/distributed_world.cpp src/domain/archive_broadcast.cpp)
  target_link_libraries(psy_mpi PUBLIC psy MPI::MPI_CXX)
  target_compile_definitions(psy_mpi PUBLIC GRANULAR_RODS_MPI)
  target_compile_options(psy_mpi PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
endif()

# The README's example of psy used alone (run by tests/cli/test_examples.py).
add_executable(example_bouncing_bead examples/bouncing_bead.cpp)
set_target_properties(example_bouncing_bead PROPERTIES OUTPUT_NAME bouncing_bead
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/examples)
target_link_libraries(example_bouncing_bead PRIVATE psy)

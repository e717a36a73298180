# psy: the DEM engine (library), its I/O layer (case reading, HDF5/XDMF results, command line)
# and the standalone executable for pure granular cases.
file(GLOB PSY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(psy STATIC ${PSY_SOURCES})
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

# Generic I/O shared by both executables: JSON reading with JSON-pointer errors, result files.
# It lives here because psy's executable must stand alone and coupling builds on psy.
# The case format's keys come from cases/schema.json (case_keys.cpp: "did you mean" suggestions).
file(READ ${CMAKE_SOURCE_DIR}/cases/schema.json CASE_SCHEMA_TEXT)
configure_file(io/src/case_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/case_schema.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/schema.json)
file(GLOB PSY_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/src/*.cpp)
add_library(psy_io STATIC ${PSY_IO_SOURCES})
add_dependencies(psy_io code_version)
target_include_directories(psy_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include
                           PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_include_directories(psy_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(psy_io PUBLIC psy nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})

add_executable(psy_exe app/main.cpp)
set_target_properties(psy_exe PROPERTIES OUTPUT_NAME psy RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(psy_exe PRIVATE psy_io)

# The README's example of psy used alone (run by tests/cli/test_examples.py).
add_executable(example_bouncing_bead examples/bouncing_bead.cpp)
set_target_properties(example_bouncing_bead PROPERTIES OUTPUT_NAME bouncing_bead
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/examples)
target_link_libraries(example_bouncing_bead PRIVATE psy)

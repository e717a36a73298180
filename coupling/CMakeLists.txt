# Above the two solver libraries, in three layers:
#   io       the application layer shared by both executables: JSON reading with JSON-pointer
#            errors, the psy scene reader, HDF5/XDMF results and checkpoints, the run loop,
#            command line, lock, progress and guards. Needs psy only, so psy's executable stands
#            alone.
#   coupling grain-rod contact (Sect. 4 and the rods' surface), the host-driven scheme (Sect. 5)
#            and the reader that turns a whole case file into psy and giraffe definitions.
#   app      the two executables: psy (granular cases) and giraffe (the host, any case).

# The case format's keys come from cases/schema.json (case_keys.cpp: "did you mean" suggestions).
file(READ ${CMAKE_SOURCE_DIR}/cases/schema.json CASE_SCHEMA_TEXT)
configure_file(io/src/case_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/case_schema.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/schema.json)
file(GLOB APP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/src/*.cpp)
list(FILTER APP_IO_SOURCES EXCLUDE REGEX "distributed_granular")  # with MPI only, below
add_library(app_io STATIC ${APP_IO_SOURCES})
add_dependencies(app_io code_version)
target_include_directories(app_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include
                           PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_include_directories(app_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(app_io PUBLIC psy nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
# psy on MPI ranks as the psy executable runs it (io/distributed_granular.hpp)
if(GRANULAR_RODS_MPI)
  target_sources(app_io PRIVATE io/src/distributed_granular.cpp)
  target_link_libraries(app_io PUBLIC psy_mpi)
endif()

file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coupling STATIC ${COUPLING_SOURCES})
target_include_directories(coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coupling PUBLIC psy app_io giraffe)

add_executable(psy_exe app/psy_main.cpp)
set_target_properties(psy_exe PROPERTIES OUTPUT_NAME psy RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(psy_exe PRIVATE app_io)

add_executable(giraffe_exe app/giraffe_main.cpp)
set_target_properties(giraffe_exe PROPERTIES OUTPUT_NAME giraffe RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(giraffe_exe PRIVATE coupling)

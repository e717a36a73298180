# coupling: grain-rod contact (Sect. 4), the host-driven scheme (Sect. 5) and the case reader
# that turns a whole case file into psy and giraffe definitions.
file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coupling STATIC ${COUPLING_SOURCES})
target_include_directories(coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coupling PUBLIC psy psy_io giraffe)

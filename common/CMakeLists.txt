# Header-only pieces that psy and giraffe both use without including each other.
add_library(common INTERFACE)
target_include_directories(common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(common INTERFACE Eigen3::Eigen)

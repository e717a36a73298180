# granular_rods: the Python module over psy, giraffe and coupling (python/README.md). It lands
# in BUILD/python/granular_rods (the package: __init__.py and the extension _core), so that
# PYTHONPATH=BUILD/python imports it.
# NO_EXTRAS: no link-time optimisation (the libraries it links are built without).
file(GLOB GRANULAR_RODS_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(granular_rods_core MODULE NO_EXTRAS ${GRANULAR_RODS_PY_SOURCES})
target_link_libraries(granular_rods_core PRIVATE coupling)
set(package_dir ${CMAKE_BINARY_DIR}/python/granular_rods)
set_target_properties(granular_rods_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
file(GLOB GRANULAR_RODS_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granular_rods/*.py)
foreach(py ${GRANULAR_RODS_PY_FILES})
  get_filename_component(name ${py} NAME)
  configure_file(${py} ${package_dir}/${name} COPYONLY)
endforeach()

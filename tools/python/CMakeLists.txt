# The `granpack` Python package: the pybind11 module _granpack (the C++ sources here) and
# the pure-Python package granpack/ beside it, assembled in build/python/granpack.
# NO_EXTRAS: no link-time optimisation (the libraries are not built with it either).
set(GRANPACK_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/granpack)
file(GLOB GRANPACK_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The keywords come from the Options structs' field lists (keywords.hpp), as the CLI's
# options do (tools/cli/field_options.hpp): no CLI code is linked.
pybind11_add_module(_granpack NO_EXTRAS ${GRANPACK_PYTHON_SOURCES})
target_link_libraries(_granpack PRIVATE granpack_solvers)
set_target_properties(_granpack PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRANPACK_PYTHON_DIR})

file(GLOB GRANPACK_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granpack/*.py)
foreach(f ${GRANPACK_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${GRANPACK_PYTHON_DIR}/${name} COPYONLY)
endforeach()

# Installed beside Debian's own modules (PREFIX/lib/python3/dist-packages).
set(GRANPACK_PYTHON_INSTALL_DIR lib/python3/dist-packages/granpack
    CACHE STRING "Install directory of the granpack Python package, relative to the prefix")
install(TARGETS _granpack LIBRARY DESTINATION ${GRANPACK_PYTHON_INSTALL_DIR})
install(FILES ${GRANPACK_PYTHON_FILES} DESTINATION ${GRANPACK_PYTHON_INSTALL_DIR})

# The CGAL reference. Only nef.cpp includes CGAL (one such translation unit costs ~70 s and
# 3.4 GB to compile); the rest of the library, and everything that uses reference.h, does not.
find_package(CGAL REQUIRED)

# The plot script is embedded in the library, so `csgrt check` can draw its PNG from anywhere.
set(CSGRT_PLOT_SCRIPT_FILE ${PROJECT_SOURCE_DIR}/examples/plot_check.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CSGRT_PLOT_SCRIPT_FILE})
file(READ ${CSGRT_PLOT_SCRIPT_FILE} CSGRT_PLOT_SCRIPT)
configure_file(plot_script.h.in ${CMAKE_CURRENT_BINARY_DIR}/csg/reference/plot_script.h @ONLY)

add_library(csgrt_reference STATIC nef.cpp polyhedral.cpp check.cpp)
target_include_directories(csgrt_reference PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(csgrt_reference PUBLIC csgrt::core PRIVATE CGAL::CGAL csgrt_warnings)

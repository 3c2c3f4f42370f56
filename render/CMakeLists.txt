find_package(OpenImageIO REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)

# Debian 12's OpenImageIO package config lists /usr/include/opencv4 among its include folders
# although OpenImageIO's headers do not need OpenCV; drop folders that do not exist rather than
# pulling in OpenCV's development packages.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_keep)
foreach(_d ${_oiio_inc})
  if(EXISTS "${_d}" OR _d MATCHES "^\\$<")
    list(APPEND _oiio_keep "${_d}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_keep}")

# The renderer library: every render/*.cpp but the command's entry point and the subcommands
# that need optional parts (the CGAL reference, the stability suite).
file(GLOB CSGRT_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER CSGRT_RENDER_SOURCES EXCLUDE REGEX "/(main|cmd_check|cmd_stability)\\.cpp$")
add_library(csgrt_render STATIC ${CSGRT_RENDER_SOURCES})
target_link_libraries(csgrt_render
  PUBLIC csgrt::core OpenImageIO::OpenImageIO TBB::tbb nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE csgrt_warnings)

add_executable(csgrt main.cpp)
target_compile_definitions(csgrt PRIVATE CSGRT_VERSION="${PROJECT_VERSION}")
target_link_libraries(csgrt PRIVATE csgrt_render csgrt_warnings)
if(TARGET csgrt_reference AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_check.cpp)
  target_sources(csgrt PRIVATE cmd_check.cpp)
  target_link_libraries(csgrt PRIVATE csgrt_reference)
  target_compile_definitions(csgrt PRIVATE CSGRT_HAVE_REFERENCE)
endif()
if(TARGET csgrt_stability AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_stability.cpp)
  target_sources(csgrt PRIVATE cmd_stability.cpp)
  target_link_libraries(csgrt PRIVATE csgrt_stability)
  target_compile_definitions(csgrt PRIVATE CSGRT_HAVE_STABILITY)
endif()
# Put the command at the top of the build folder: ./build/csgrt
set_target_properties(csgrt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS csgrt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

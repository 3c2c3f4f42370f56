find_package(OpenImageIO REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
# OpenSCAD's 2-D subsystem (render/readers/shapes2d/): polygon clipping and offsets (Clipper 1, the
# library OpenSCAD uses), text (FreeType, HarfBuzz, fontconfig), DXF and SVG import.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLIPPER REQUIRED IMPORTED_TARGET polyclipping)
pkg_check_modules(FONTS REQUIRED IMPORTED_TARGET freetype2 harfbuzz fontconfig)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)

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
# Global: the golden-image tests compare images with OpenImageIO directly.
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES IMPORTED_GLOBAL TRUE)

# The image module: the only code that links OpenImageIO, loaded at run time when an image is
# read or written (render/image/image_module_abi.h says why).
set(CSGRT_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/csgrt)
add_library(csgrt_oiio MODULE image/oiio_module.cpp)
target_include_directories(csgrt_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(csgrt_oiio PRIVATE OpenImageIO::OpenImageIO csgrt_warnings)
set_target_properties(csgrt_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS csgrt_oiio LIBRARY DESTINATION ${CSGRT_MODULE_INSTALL_DIR})

# The renderer library: the renderer itself (render/), the image output (render/image/) but its
# OpenImageIO module, and the scene readers (render/readers/, with the OpenSCAD reader's 2-D
# shapes in render/readers/shapes2d/).
file(GLOB CSGRT_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/readers/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/readers/shapes2d/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/texture/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mit_grid/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/distributed/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/modules/*.cpp)
list(FILTER CSGRT_RENDER_SOURCES EXCLUDE REGEX "/(oiio_module|mpi_module)\\.cpp$")
add_library(csgrt_render STATIC ${CSGRT_RENDER_SOURCES})
target_link_libraries(csgrt_render
  PUBLIC csgrt::core csgrt_packet TBB::tbb nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
  PRIVATE csgrt_warnings PkgConfig::CLIPPER PkgConfig::FONTS PkgConfig::DXFLIB PkgConfig::LIBXML2)
# hull() and minkowski() of meshes: CGAL's convex_hull_3 (csg/reference/convex_hull.h).
target_link_libraries(csgrt_render PRIVATE csgrt_convex_hull)
add_dependencies(csgrt_render csgrt_oiio)
# OpenSCAD's 3-D import() of 3MF (lib3mf 1.8, the interface openscad 2021 links) and of zipped
# AMF (libzip, which lib3mf also uses), render/readers/import_3mf.cpp and import_amf.cpp.
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
target_link_libraries(csgrt_render PRIVATE PkgConfig::LIB3MF PkgConfig::LIBZIP)
# Where the modules are looked for (render/modules/module_loader.cpp): relative to the installed
# program, and in the build (each module's build path goes to the file that loads it).
file(RELATIVE_PATH _module_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CSGRT_MODULE_INSTALL_DIR})
# MPI (render/distributed/): a module like the image module, built when MPI is found, loaded only
# when an MPI launcher started csgrt. MPI's C API from C++ (its C++ bindings are deprecated).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
set(_mpi_defs)
if(MPI_CXX_FOUND)
  add_library(csgrt_mpi MODULE distributed/mpi_module.cpp)
  target_include_directories(csgrt_mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(csgrt_mpi PRIVATE MPI::MPI_CXX csgrt_warnings)
  target_compile_definitions(csgrt_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  set_target_properties(csgrt_mpi PROPERTIES CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS csgrt_mpi LIBRARY DESTINATION ${CSGRT_MODULE_INSTALL_DIR})
  add_dependencies(csgrt_render csgrt_mpi)
  list(APPEND _mpi_defs CSGRT_WITH_MPI "CSGRT_MPI_MODULE_BUILD_PATH=\"$<TARGET_FILE:csgrt_mpi>\"")
  message(STATUS "csgrt: MPI found (${MPI_CXX_LIBRARIES}): mpirun renders across ranks")
else()
  message(STATUS "csgrt: MPI not found: a csgrt started by mpirun will refuse to run")
endif()
set_source_files_properties(distributed/mpi_session.cpp PROPERTIES COMPILE_DEFINITIONS
  "${_mpi_defs}")
set_source_files_properties(image/image_module.cpp PROPERTIES COMPILE_DEFINITIONS
  "CSGRT_MODULE_BUILD_PATH=\"$<TARGET_FILE:csgrt_oiio>\"")
set_source_files_properties(modules/module_loader.cpp PROPERTIES COMPILE_DEFINITIONS
  "CSGRT_MODULE_DIR_FROM_BIN=\"${_module_from_bin}\"")

# The csgrt command (render/cli/): one file per subcommand. `check` needs the CGAL reference,
# which a build may leave out (CSGRT_BUILD_REFERENCE=OFF).
file(GLOB CSGRT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(FILTER CSGRT_CLI_SOURCES EXCLUDE REGEX "/(main|cmd_check)\\.cpp$")
add_library(csgrt_cli STATIC ${CSGRT_CLI_SOURCES})
target_link_libraries(csgrt_cli PUBLIC csgrt_render csgrt_stability CLI11::CLI11 PRIVATE csgrt_warnings)

add_executable(csgrt cli/main.cpp)
target_compile_definitions(csgrt PRIVATE CSGRT_VERSION="${PROJECT_VERSION}")
target_link_libraries(csgrt PRIVATE csgrt_cli csgrt_warnings)
if(TARGET csgrt_reference)
  target_sources(csgrt PRIVATE cli/cmd_check.cpp)
  target_link_libraries(csgrt PRIVATE csgrt_reference)
  target_compile_definitions(csgrt PRIVATE CSGRT_HAVE_REFERENCE)
endif()
# Put the command at the top of the build folder: ./build/csgrt
set_target_properties(csgrt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS csgrt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

cmake_minimum_required(VERSION 3.22)
project(csgrt VERSION 0.1.0 DESCRIPTION "CSG-focused solid-modeling ray tracer" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CSGRT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(CSGRT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CSGRT_BUILD_RENDER "Build the renderer and the csgrt command" ON)
option(CSGRT_BUILD_REFERENCE "Build the CGAL Nef reference (csg/reference, slow to compile)" ON)
option(CSGRT_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" OFF)
set(CSGRT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- Build settings shared by every target: warnings and floating-point semantics -------------
add_library(csgrt_warnings INTERFACE)
target_compile_options(csgrt_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                       -Wnon-virtual-dtor -Werror=switch -Werror=return-type)
# gcc 12 reports a false -Wrestrict inside std::string concatenation at -O3 (GCC PR 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(csgrt_warnings INTERFACE -Wno-restrict)
endif()
if(CSGRT_WERROR)
  target_compile_options(csgrt_warnings INTERFACE -Werror)
endif()

add_library(csgrt_fp INTERFACE)
# gcc contracts a*b+c into FMA when the target has it; the geometry code relies on exact
# antisymmetries (watertight edge functions) that contraction breaks.
target_compile_options(csgrt_fp INTERFACE -ffp-contract=off)

if(CSGRT_SANITIZE)
  add_compile_options(-fsanitize=${CSGRT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CSGRT_SANITIZE})
  # gcc 12's -Wmaybe-uninitialized is unreliable under -fsanitize (false reports inside
  # libstdc++'s std::regex and std::function; see the GCC manual's note on -fsanitize=address).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# --- The core libraries, bottom to top: base <- primitives <- core (the CSG tree) -------------
# csg/base: math, spans and their merges, the BVH, located input errors. Depends on nothing else.
file(GLOB CSGRT_BASE_SOURCES CONFIGURE_DEPENDS csg/base/*.cpp)
add_library(csgrt_base STATIC ${CSGRT_BASE_SOURCES})
# primitives/: one file pair per solid; each answers spans along a ray in its own object space.
file(GLOB CSGRT_PRIMITIVE_SOURCES CONFIGURE_DEPENDS primitives/*.cpp primitives/profile/*.cpp)
add_library(csgrt_primitives STATIC ${CSGRT_PRIMITIVE_SOURCES})
# csg/: the Node tree readers build and the compiled tree rays are evaluated against.
file(GLOB CSGRT_TREE_SOURCES CONFIGURE_DEPENDS csg/*.cpp)
add_library(csgrt_core STATIC ${CSGRT_TREE_SOURCES})
add_library(csgrt::core ALIAS csgrt_core)
target_link_libraries(csgrt_base PUBLIC Eigen3::Eigen csgrt_fp)
target_link_libraries(csgrt_primitives PUBLIC csgrt_base)
target_link_libraries(csgrt_core PUBLIC csgrt_primitives)
foreach(lib csgrt_base csgrt_primitives csgrt_core)
  string(REPLACE "csgrt_" "" export_name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${export_name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/csgrt>)
  target_link_libraries(${lib} PRIVATE $<BUILD_INTERFACE:csgrt_warnings>)
endforeach()

# --- primitives/simd: span tests on packets of rays (Google Highway, one binary dispatching to
# the best SIMD target at run time). Beside the installed core, not part of it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CSGRT_HWY REQUIRED IMPORTED_TARGET libhwy)
file(GLOB CSGRT_SIMD_SOURCES CONFIGURE_DEPENDS primitives/simd/*.cpp)
add_library(csgrt_simd STATIC ${CSGRT_SIMD_SOURCES})
target_link_libraries(csgrt_simd PUBLIC csgrt_primitives PkgConfig::CSGRT_HWY
                      PRIVATE csgrt_warnings)
# csg/packet: the tree's first-hit and shadow queries on packets of rays, through those kernels.
file(GLOB CSGRT_PACKET_SOURCES CONFIGURE_DEPENDS csg/packet/*.cpp)
add_library(csgrt_packet STATIC ${CSGRT_PACKET_SOURCES})
target_link_libraries(csgrt_packet PUBLIC csgrt_core csgrt_simd PRIVATE csgrt_warnings)

# --- The CGAL reference (the only code that includes CGAL) ------------------------------------
if(CSGRT_BUILD_REFERENCE)
  add_subdirectory(csg/reference)
endif()

# --- The stability suite (csgrt stability and its CTest cases) --------------------------------
add_subdirectory(csg/stability)

# --- CGAL for hull() and minkowski(), linked by the renderer: the convex hull and the
# corefinement booleans of a CSG subtree (no Nef, always built), and the Nef convex decomposition
# of a non-convex minkowski() operand (one translation unit, only with the CGAL reference) ----
if(CSGRT_BUILD_RENDER)
  find_package(CGAL REQUIRED)
  if(CSGRT_BUILD_REFERENCE)
    set(_convex_decomposition csg/reference/convex_decomposition.cpp)
  else()
    set(_convex_decomposition csg/reference/convex_decomposition_unavailable.cpp)
  endif()
  add_library(csgrt_convex_hull STATIC csg/reference/convex_hull.cpp
              csg/reference/mesh_boolean.cpp ${_convex_decomposition})
  target_link_libraries(csgrt_convex_hull PUBLIC csgrt::core PRIVATE CGAL::CGAL csgrt_warnings)
endif()

# --- The renderer and the command --------------------------------------------------------------
if(CSGRT_BUILD_RENDER)
  add_subdirectory(render)
endif()

if(CSGRT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- Install: headers, the library and a CMake package (find_package(csgrt)) ------------------
# The public API: what a library user builds trees and casts rays with (examples/library_user).
# Internal headers (the mesh edge helpers, the tree's compiler) are not installed.
set(CSGRT_PUBLIC_HEADERS
  csg/base/math.h csg/base/span.h csg/base/bvh.h csg/base/input_error.h csg/base/source_loc.h
  primitives/primitive.h primitives/sphere.h primitives/box.h primitives/cone.h
  primitives/torus.h primitives/halfspace.h primitives/triangle.h primitives/mesh.h
  primitives/polymesh.h primitives/tessellate.h primitives/linear_extrude.h
  primitives/rotate_extrude.h primitives/profile/profile2d.h
  csg/node.h csg/tree.h)
install(TARGETS csgrt_base csgrt_primitives csgrt_core csgrt_fp EXPORT csgrtTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/csgrt)
foreach(h ${CSGRT_PUBLIC_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/csgrt/${dir})
endforeach()
install(EXPORT csgrtTargets NAMESPACE csgrt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csgrt)
configure_package_config_file(cmake/csgrtConfig.cmake.in
  ${PROJECT_BINARY_DIR}/csgrtConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csgrt)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/csgrtConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/csgrtConfig.cmake ${PROJECT_BINARY_DIR}/csgrtConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/csgrt)

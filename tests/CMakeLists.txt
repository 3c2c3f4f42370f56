find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder: every .cpp in tests/<dir> goes into csgrt_<dir>_tests.
# Tests are discovered when ctest runs (PRE_TEST), so a sanitizer build does not run them twice.
function(csgrt_test_dir dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(target csgrt_${dir}_tests)
  add_executable(${target} ${srcs})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main csgrt_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    CSGRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CSGRT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${dir})
endfunction()

csgrt_test_dir(csg csgrt::core csgrt_packet)
csgrt_test_dir(primitives csgrt::core)
# The packet kernels against the scalar primitives on every SIMD target (packet_spans_test.cpp).
pkg_check_modules(CSGRT_HWY_TEST REQUIRED IMPORTED_TARGET libhwy-test)
target_link_libraries(csgrt_primitives_tests PRIVATE csgrt_simd PkgConfig::CSGRT_HWY_TEST)
# Replaces the global operator new to count allocations; sanitizers replace it too.
if(NOT CSGRT_SANITIZE)
  csgrt_test_dir(alloc csgrt::core)
  # The renderer's sample loop (render_no_alloc_test.cpp).
  if(TARGET csgrt_render)
    target_link_libraries(csgrt_alloc_tests PRIVATE csgrt_render)
  endif()
endif()
# The renderer's suites: cameras, shading, images (render) and golden images (golden).
if(TARGET csgrt_render)
  csgrt_test_dir(render csgrt_cli)
  add_dependencies(csgrt_render_tests csgrt)  # the command tests run ./csgrt
  # The text tests read glyph outlines with FreeType and unite them with Clipper themselves.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CSGRT_TEST_TEXT REQUIRED IMPORTED_TARGET freetype2 polyclipping)
  target_link_libraries(csgrt_render_tests PRIVATE PkgConfig::CSGRT_TEST_TEXT)
  # The image's bytes on every SIMD target (byte_encoding_test.cpp).
  target_link_libraries(csgrt_render_tests PRIVATE PkgConfig::CSGRT_HWY_TEST)
  csgrt_test_dir(golden csgrt_render)
  # mpirun csgrt render (tests/mpi): labelled mpi, so the ThreadSanitizer lane (which runs the
  # render label) leaves MPI's uninstrumented libraries out.
  if(TARGET csgrt_mpi)
    csgrt_test_dir(mpi)
    add_dependencies(csgrt_mpi_tests csgrt csgrt_mpi)
  endif()
  target_link_libraries(csgrt_golden_tests PRIVATE OpenImageIO::OpenImageIO)
endif()

# The allocation suite's shading test (shading_alloc_test.cpp) needs the renderer library.
if(TARGET csgrt_render AND TARGET csgrt_alloc_tests)
  target_link_libraries(csgrt_alloc_tests PRIVATE csgrt_render)
endif()

# Further suites register themselves in their own CMakeLists (render, reference, ...).
file(GLOB extra CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(f ${extra})
  get_filename_component(d ${f} DIRECTORY)
  add_subdirectory(${d})
endforeach()

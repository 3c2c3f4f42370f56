# The CGAL reference suite (label "cgal": `ctest -LE cgal` skips it locally; CI runs it).
if(NOT TARGET csgrt_reference)
  return()
endif()
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(csgrt_reference_tests ${srcs})
target_link_libraries(csgrt_reference_tests PRIVATE csgrt_reference csgrt::core GTest::gtest
                      GTest::gtest_main csgrt_warnings)
target_compile_definitions(csgrt_reference_tests PRIVATE
  CSGRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CSGRT_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(csgrt_reference_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS cgal)

# The command itself on the classic scene: exit 0 means csgrt-polyhedral agreed with Nef.
if(TARGET csgrt AND EXISTS ${PROJECT_SOURCE_DIR}/examples/classic.json)
  add_test(NAME check_command_classic
           COMMAND csgrt check ${PROJECT_SOURCE_DIR}/examples/classic.json --rays 200
                   --levels 0,1,2 --csv ${CMAKE_CURRENT_BINARY_DIR}/classic_check.csv)
  set_tests_properties(check_command_classic PROPERTIES LABELS cgal)
endif()

# The two example scenes `csgrt check` failed on: all_primitives.json crashed inside CGAL from
# level 1 up (a sphere resting on the floor at one vertex); cube_minus_spheres.json (300
# subtrahends) took ~10 minutes per level before the pairwise unions (now ~20 s for level 0).
if(TARGET csgrt AND EXISTS ${PROJECT_SOURCE_DIR}/examples/all_primitives.json)
  add_test(NAME check_command_all_primitives
           COMMAND csgrt check ${PROJECT_SOURCE_DIR}/examples/all_primitives.json --rays 100
                   --levels 1 --no-plot --csv ${CMAKE_CURRENT_BINARY_DIR}/all_primitives_check.csv)
  set_tests_properties(check_command_all_primitives PROPERTIES LABELS cgal TIMEOUT 300)
endif()
if(TARGET csgrt AND EXISTS ${PROJECT_SOURCE_DIR}/examples/cube_minus_spheres.json)
  add_test(NAME check_command_cube_minus_spheres
           COMMAND csgrt check ${PROJECT_SOURCE_DIR}/examples/cube_minus_spheres.json --rays 100
                   --levels 0 --no-plot
                   --csv ${CMAKE_CURRENT_BINARY_DIR}/cube_minus_spheres_check.csv)
  set_tests_properties(check_command_cube_minus_spheres PROPERTIES LABELS cgal TIMEOUT 300)
endif()

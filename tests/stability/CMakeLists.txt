# One GoogleTest per stability case (parameterized over csgrt::StabilityCases()).
if(TARGET csgrt_stability)
  add_executable(csgrt_stability_tests stability_test.cpp)
  target_link_libraries(csgrt_stability_tests PRIVATE csgrt_stability GTest::gtest
                        GTest::gtest_main csgrt_warnings)
  gtest_discover_tests(csgrt_stability_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS stability TIMEOUT 300)
endif()

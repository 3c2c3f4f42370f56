# The numerical stability suite: the cases as data and functions (csgrt stability, and one
# GoogleTest per case in tests/stability). References are evaluated in __float128 (libquadmath,
# part of GCC's runtime).
file(GLOB CSGRT_STABILITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(csgrt_stability STATIC ${CSGRT_STABILITY_SOURCES})
target_link_libraries(csgrt_stability PUBLIC csgrt::core PRIVATE quadmath csgrt_warnings)

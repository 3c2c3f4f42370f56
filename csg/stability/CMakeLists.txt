# The numerical stability suite: the cases as data and functions (csgrt stability, and one
# GoogleTest per case in tests/stability). References are evaluated in __float128 (libquadmath,
# part of GCC's runtime).
set(CSGRT_STABILITY_SOURCES stability.cpp reference.cpp cases_sphere_box.cpp cases_csg.cpp
    cases_tree.cpp cases_badnum.cpp)
set(CSGRT_STABILITY_DEFS)
# Cases for primitives that are still being written join once their sources exist.
function(csgrt_stability_optional prim_source def)
  set(files ${ARGN})
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/primitives/${prim_source})
    return()
  endif()
  foreach(f ${files})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
      return()
    endif()
  endforeach()
  set(CSGRT_STABILITY_SOURCES ${CSGRT_STABILITY_SOURCES} ${files} PARENT_SCOPE)
  set(CSGRT_STABILITY_DEFS ${CSGRT_STABILITY_DEFS} ${def} PARENT_SCOPE)
endfunction()
csgrt_stability_optional(cone.cpp CSGRT_STABILITY_HAVE_CONE cases_cone.cpp cases_scene.cpp)
csgrt_stability_optional(torus.cpp CSGRT_STABILITY_HAVE_TORUS cases_torus.cpp)
csgrt_stability_optional(mesh.cpp CSGRT_STABILITY_HAVE_MESH cases_mesh.cpp)
add_library(csgrt_stability STATIC ${CSGRT_STABILITY_SOURCES})
target_link_libraries(csgrt_stability PUBLIC csgrt::core PRIVATE quadmath csgrt_warnings)
target_compile_definitions(csgrt_stability PRIVATE ${CSGRT_STABILITY_DEFS})

# Fuzz harnesses: one per reader, one for the ray protocol of `csgrt spans`, one for the
# span algebra and random CSG trees. Each defines LLVMFuzzerTestOneInput.
#
# Always: csgrt_fuzz_replay_<name> links the harness into replay_main.cpp and CTest replays the
# checked-in corpus (corpus/<name>/, every crash found included) with it, label "fuzz", so the
# ordinary gcc build and the sanitizer lanes run the corpus without clang.
#
# With -DCSGRT_BUILD_FUZZERS=ON (clang only): csgrt_fuzz_<name> are libFuzzer binaries and the
# libraries they test are compiled with coverage instrumentation. tests/fuzz/run_fuzzers.sh
# configures such a build (with ASan + UBSan) and runs a fuzzing session.
option(CSGRT_BUILD_FUZZERS "Build the libFuzzer harnesses (needs clang)" OFF)

set(CSGRT_FUZZ_HARNESSES scene_json openscad_csg mit6837 mesh spans_protocol span_algebra)

if(CSGRT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CSGRT_BUILD_FUZZERS needs clang (CXX=clang++); this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Coverage feedback from the code under test, not only from the harness.
  foreach(lib csgrt_base csgrt_primitives csgrt_core csgrt_render)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
  endforeach()
endif()

if(NOT TARGET csgrt_render)
  return()  # every harness but two needs the readers; keep them together
endif()

foreach(name ${CSGRT_FUZZ_HARNESSES})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(CSGRT_BUILD_FUZZERS)
    add_executable(csgrt_fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(csgrt_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(csgrt_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(csgrt_fuzz_${name} PRIVATE csgrt_render csgrt_warnings)
    # libFuzzer replays a folder when told to run no new inputs.
    add_test(NAME fuzz_replay_${name} COMMAND csgrt_fuzz_${name} -runs=0 ${corpus})
  else()
    add_executable(csgrt_fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(csgrt_fuzz_replay_${name} PRIVATE csgrt_render csgrt_warnings)
    add_test(NAME fuzz_replay_${name} COMMAND csgrt_fuzz_replay_${name} ${corpus})
  endif()
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()

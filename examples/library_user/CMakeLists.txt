# A separate project that uses an installed csgrt as a library:
#   cmake --install build --prefix /some/prefix
#   cmake -S examples/library_user -B /tmp/user -DCMAKE_PREFIX_PATH=/some/prefix
cmake_minimum_required(VERSION 3.22)
project(csgrt_library_user LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(csgrt 0.1 REQUIRED)
add_executable(span_algebra_example span_algebra_example.cpp)
target_link_libraries(span_algebra_example PRIVATE csgrt::core)

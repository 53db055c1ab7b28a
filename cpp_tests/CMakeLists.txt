# The C++/Eigen harness (GoogleTest) and the header compile checks.
find_package(GTest REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

add_executable(graspforce_cpp_tests
  vectors.cpp reference.cpp harness.cpp
  test_cross_check.cpp test_c_api.cpp test_wrapper.cpp test_models.cpp)
target_link_libraries(graspforce_cpp_tests PRIVATE graspforce::graspforce Eigen3::Eigen GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_compile_definitions(graspforce_cpp_tests PRIVATE
  GRASPFORCE_VECTORS="${PROJECT_SOURCE_DIR}/tests/data/vectors.json")
# Listing the tests runs the executable, which reads the vectors to name its cases.
gtest_discover_tests(graspforce_cpp_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60)

# graspforce.h standalone and included twice as C99, C11 (where the ABI layout is also pinned)
# and C++17; graspforce.hpp standalone and twice.
add_executable(header_c99 header/header_c.c)
add_executable(header_c11 header/header_c.c)
set_target_properties(header_c11 PROPERTIES C_STANDARD 11)
add_executable(header_only_cxx header/header_only_cxx.cpp)
add_executable(header_cxx header/header_cxx.cpp)
foreach(t header_c99 header_c11 header_only_cxx header_cxx)
  target_link_libraries(${t} PRIVATE graspforce::graspforce)
  add_test(NAME ${t} COMMAND ${t})
endforeach()

# The C API's steady state under valgrind: as many allocations for 1000 control ticks as for 10.
add_executable(steady_state steady_state.c)
target_link_libraries(steady_state PRIVATE graspforce::graspforce m)
find_program(VALGRIND valgrind)
if(VALGRIND AND NOT GRASPFORCE_SANITIZE)
  add_test(NAME valgrind_heap_steady_state
           COMMAND ${CMAKE_COMMAND} -D VALGRIND=${VALGRIND} -D PROGRAM=$<TARGET_FILE:steady_state>
                   -P ${PROJECT_SOURCE_DIR}/cmake/heap_steady_state.cmake)
endif()

# Grasp analysis (force closure, max_wrench, min_friction) through the C API and the wrapper.
add_executable(graspforce_cpp_analysis_tests test_analysis.cpp)
target_link_libraries(graspforce_cpp_analysis_tests PRIVATE graspforce::graspforce GTest::gtest GTest::gtest_main)
gtest_discover_tests(graspforce_cpp_analysis_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60)

# The epsilon quality against qhull's convex hull (reentrant libqhull_r, Debian's libqhull-dev).
find_path(QHULL_R_INCLUDE libqhull_r/qhull_ra.h REQUIRED)
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)
add_executable(graspforce_cpp_epsilon_tests test_epsilon.cpp)
target_include_directories(graspforce_cpp_epsilon_tests PRIVATE ${QHULL_R_INCLUDE})
target_link_libraries(graspforce_cpp_epsilon_tests PRIVATE graspforce::graspforce Eigen3::Eigen GTest::gtest
  GTest::gtest_main ${QHULL_R_LIBRARY})
gtest_discover_tests(graspforce_cpp_epsilon_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60)

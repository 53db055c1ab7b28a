# Tests beyond cpp_tests/: the shared vectors' generator, valgrind runs, and the installed package
# used from another project through find_package and through pkg-config.

# The Python package's suite (python/tests, pytest) runs from scripts/test-all in a fresh virtual
# environment with the package installed by pip, as a user installs it; ctest keeps the check of
# the shared vectors' generator, which needs only the standard library.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME test_vectors_up_to_date
           COMMAND ${Python3_EXECUTABLE} "${PROJECT_SOURCE_DIR}/tests/data/make_vectors.py" --check)
endif()

# Memcheck sees the C and C++ side and the Rust library together; pointless under ASan.
find_program(VALGRIND valgrind)
if(VALGRIND AND NOT GRASPFORCE_SANITIZE)
  set(_memcheck ${VALGRIND} --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect)
  if(GRASPFORCE_BUILD_EXAMPLES)
    add_test(NAME valgrind_paper_examples COMMAND ${_memcheck} $<TARGET_FILE:paper_examples>)
  endif()
  add_test(NAME valgrind_c_api_and_wrapper
           COMMAND ${_memcheck} $<TARGET_FILE:graspforce_cpp_tests> --gtest_filter=CApi*:Wrapper*)
endif()

add_test(NAME installed_package_consumers
  COMMAND ${CMAKE_COMMAND}
          -D BUILD_DIR=${CMAKE_BINARY_DIR}
          -D SOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/consumer
          -D WORK_DIR=${CMAKE_BINARY_DIR}/consumer
          -D C_COMPILER=${CMAKE_C_COMPILER}
          -D CXX_COMPILER=${CMAKE_CXX_COMPILER}
          -P ${PROJECT_SOURCE_DIR}/tests/consumer/run.cmake)

# The demo (the paper's examples through the C API, linked shared and static) and the
# controller-loop example (C++ wrapper). Each runs as a test: they exit 1 on a mismatch.
add_executable(paper_examples paper_examples.c)
target_link_libraries(paper_examples PRIVATE graspforce::graspforce m)
add_test(NAME paper_examples COMMAND paper_examples)

add_executable(paper_examples_static paper_examples.c)
target_link_libraries(paper_examples_static PRIVATE graspforce::graspforce_static m)
add_test(NAME paper_examples_static COMMAND paper_examples_static)

add_executable(controller_loop controller_loop.cpp)
target_link_libraries(controller_loop PRIVATE graspforce::graspforce)
add_test(NAME controller_loop COMMAND controller_loop)
add_test(NAME controller_loop_report_method COMMAND controller_loop --report)
set_tests_properties(controller_loop controller_loop_report_method PROPERTIES
  PASS_REGULAR_EXPRESSION "worst tick .*; 0 failed ticks")

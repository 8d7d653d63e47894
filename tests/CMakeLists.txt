find_package(GTest REQUIRED)
include(GoogleTest)

# Tests mirror the source files: test_<concern>.cpp for src/<concern>.cpp.
add_executable(restitution_tests
  support.cpp
  test_support.cpp
  test_chain.cpp
  test_io.cpp
  test_spectrum.cpp
  test_first_return.cpp
  test_hard_wall.cpp
  test_md_crosscheck.cpp
  test_md.cpp
  test_soft_wall.cpp
  test_fast_path.cpp
  test_observers.cpp
)
target_compile_options(restitution_tests PRIVATE ${RESTITUTION_WARNINGS})
# quadmath (gcc's own, libgcc-12-dev): quad-precision references for the anchor phases.
target_link_libraries(restitution_tests PRIVATE restitution::core GTest::gtest GTest::gtest_main
                      quadmath)
gtest_discover_tests(restitution_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The command line, end to end (exit codes, one-line errors, JSON keys, CSV files), and every
# `build/restitution ...` line of README.md, run by Debian's Python.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES ENVIRONMENT "RESTITUTION_EXE=$<TARGET_FILE:restitution>" TIMEOUT 600)

add_test(NAME example_eta_vs_n COMMAND eta_vs_n)
set_tests_properties(example_eta_vs_n PROPERTIES PASS_REGULAR_EXPRESSION "p = 8  E_1")

# Install into a scratch prefix and build examples/downstream against it with find_package.
add_test(NAME install_and_find_package
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/downstream
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_find_package.cmake)
set_tests_properties(install_and_find_package PROPERTIES PASS_REGULAR_EXPRESSION "eta = 0.9087639327"
                     TIMEOUT 300)

# The Python module, from the build tree (and once installed into a scratch prefix).
add_test(NAME python_module
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_module PROPERTIES TIMEOUT 600 ENVIRONMENT
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RESTITUTION_EXE=$<TARGET_FILE:restitution>;RESTITUTION_BUILD_DIR=${PROJECT_BINARY_DIR}")

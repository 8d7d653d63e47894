find_package(GTest REQUIRED)
include(GoogleTest)

# Tests mirror the headers: tests/test_<header>.cpp for include/restitution/<header>.hpp (the
# public face), tests/engine/test_<kernel>.cpp for src/engine/<kernel>.hpp (the engine room,
# reached through the private include path), tests/reproduce/ for the claims table's machinery,
# tests/sweep/ for the sweep's spec, identity, store and reports.
add_executable(restitution_tests
  support.cpp
  test_support.cpp
  test_errors.cpp
  test_files.cpp
  test_vocabulary.cpp
  test_version.cpp
  test_chain.cpp
  test_chain_file.cpp
  test_spectrum.cpp
  test_observer.cpp
  test_recorders.cpp
  test_hard_wall.cpp
  test_soft_wall.cpp
  test_perturbation.cpp
  test_md.cpp
  test_collide.cpp
  test_thermal.cpp
  test_exact.cpp
  test_schema.cpp
  test_io.cpp
  test_stats.cpp
  test_threads.cpp
  test_checkpoint.cpp
  engine/test_accurate_trig.cpp
  engine/test_simd.cpp
  engine/test_bonds.cpp
  engine/test_first_return.cpp
  engine/test_fast_pass.cpp
  engine/test_modal_state.cpp
  engine/test_impact_loop.cpp
  engine/test_wall_modes.cpp
  engine/test_scaling.cpp
  engine/test_sinc_kernel.cpp
  engine/test_nufft.cpp
  engine/test_chunked_series.cpp
  engine/test_relaxed_convolution.cpp
  engine/test_convolution_engine.cpp
  reproduce/test_asymptote_theory.cpp
  reproduce/test_rules.cpp
  reproduce/test_rod_model.cpp
  test_points.cpp
  sweep/test_canonical.cpp
  sweep/test_spec.cpp
  sweep/test_store.cpp
  sweep/test_report.cpp
)
target_compile_options(restitution_tests PRIVATE ${RESTITUTION_WARNINGS} ${RESTITUTION_FRONT_END_OPT})
# The engine room's tests instantiate its kernels in their own files: those keep the library's -O3.
file(GLOB engine_tests ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_*.cpp)
if(RESTITUTION_FRONT_END_OPT)
  set_source_files_properties(${engine_tests} PROPERTIES COMPILE_OPTIONS -O3)
endif()
target_include_directories(restitution_tests PRIVATE ${PROJECT_SOURCE_DIR}/src
                           ${CMAKE_CURRENT_SOURCE_DIR})
# quadmath (gcc's own, libgcc-12-dev): quad-precision references for the anchor phases.
target_link_libraries(restitution_tests PRIVATE restitution::core restitution_reproduce
                      restitution_workflows GTest::gtest
                      GTest::gtest_main quadmath)
gtest_discover_tests(restitution_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The command line, end to end (exit codes, one-line errors, JSON keys, CSV files), and every
# `build/restitution ...` line of README.md and docs/, run by Debian's Python: one ctest test per
# file.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# One ctest test per pytest file of tests/<folder>/, named <prefix>_<file without test_>.
function(add_pytest_files folder prefix timeout environment)
  file(GLOB suites CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.py)
  foreach(path IN LISTS suites)
    get_filename_component(suite ${path} NAME_WE)
    string(REPLACE "test_" "${prefix}_" name ${suite})
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${path}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${environment}" TIMEOUT ${timeout})
  endforeach()
endfunction()
add_pytest_files(cli cli 600 "RESTITUTION_EXE=$<TARGET_FILE:restitution>")

# reproduce's verdicts: the same with and without --quick, idle and beside two busy loops (the
# full run: ~5 min on 2 cores).
add_test(NAME verdicts
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/verdicts
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(verdicts PROPERTIES ENVIRONMENT "RESTITUTION_EXE=$<TARGET_FILE:restitution>" TIMEOUT 2400
                     LABELS long)

# The values recorded before the library's layout change, bit for bit (tests/golden).
add_test(NAME golden
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/golden
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(golden PROPERTIES ENVIRONMENT "RESTITUTION_EXE=$<TARGET_FILE:restitution>" TIMEOUT 600)

# The include graph: no public header reaches the engine room, MD does not reach the modal
# engine, every public header compiles on its own (g++ -MM / -fsyntax-only).
add_test(NAME include_graph
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_graph.py
                 --compiler ${CMAKE_CXX_COMPILER} --source ${PROJECT_SOURCE_DIR}
                 --generated ${PROJECT_BINARY_DIR}/generated)

# The words of the repository: no file speaks of the process that made it (the patterns are in
# tests/docs_words.py), no prose page in the first person, and every relative link of a page
# reaches its file and heading. It passes with a message outside a git checkout.
add_test(NAME docs_words
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_words.py --root ${PROJECT_SOURCE_DIR})

add_test(NAME example_eta_vs_n COMMAND eta_vs_n)
set_tests_properties(example_eta_vs_n PROPERTIES PASS_REGULAR_EXPRESSION "p = 8  E_1")

# Install into a scratch prefix and build examples/downstream against it with find_package: it
# must give the CLI's eta (the run loop lives in the library, not in the headers): to 15 digits,
# since the last bits follow the instruction set the build targets (-march=native).
add_test(NAME install_and_find_package
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/downstream
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_find_package.cmake)
set_tests_properties(install_and_find_package PROPERTIES
                     PASS_REGULAR_EXPRESSION "eta = 0.908763932740178[0-9]*, f = 8, installed headers: no engine"
                     TIMEOUT 300)

# The Python module, from the build tree, one ctest test per file (so that ctest -j balances
# them); its packaging (pip builds the whole library again with CMake, ~4 min on 2 cores; the
# notebook, mypy on the stubs, pkg-config) is in the long suites.
add_pytest_files(python python 1200
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RESTITUTION_EXE=$<TARGET_FILE:restitution>;RESTITUTION_BUILD_DIR=${PROJECT_BINARY_DIR}")
set_tests_properties(python_packaging PROPERTIES LABELS long)

# A real one-node Slurm (munged, slurmctld, slurmd started and stopped by the test) runs the job
# scripts of examples/slurm: an array job whose merged stores equal the single-store sweep, and
# the MPI variant. `make test-slurm` runs it alone.
add_test(NAME slurm
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/slurm
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES ENVIRONMENT "RESTITUTION_EXE=$<TARGET_FILE:restitution>"
                     TIMEOUT 600)

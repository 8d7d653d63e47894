cmake_minimum_required(VERSION 3.25)
project(restitution VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Coefficient of restitution of one-dimensional harmonic chains")

option(RESTITUTION_BUILD_TESTS "Build the test suite" ON)
# Off by default, so that what a plain `cmake` build installs (the library, the Python package
# that `pip install .` builds) runs on any x86-64; the presets of `make` turn it on, for speed on
# the machine that builds and runs (and the golden values are recorded with it).
option(RESTITUTION_NATIVE "Optimise the mode loops for this machine's CPU (-march=native)" OFF)
option(RESTITUTION_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(RESTITUTION_FUZZ "Build the libFuzzer harnesses (clang) with ASan and UBSan" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke lapack)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# -Wno-psabi: the engine's 8-lane vector types change the calling convention on CPUs without
# AVX-512; they live in inline functions of the private engine room and never cross an ABI.
set(RESTITUTION_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wno-psabi)
if(RESTITUTION_SANITIZE)
  # Undefined behaviour stops the run (a test then fails), not a line of output.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RESTITUTION_FUZZ)
  # -Wno-pass-failed: clang reports every `omp simd` loop it leaves scalar under the sanitizers.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
endif()

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/restitution/version.hpp @ONLY)
include(GNUInstallDirs)
# Debian's Python with numpy and matplotlib (CMakePresets.json sets /usr/bin/python3): the
# figures of `restitution reproduce`, the Python module and the CLI tests all use it.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
configure_file(cmake/paths.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/paths.hpp @ONLY)

# ---- the library: the public face (include/restitution/, one .cpp each in src/) and the
# engine room (src/engine/: kernels, never installed) ----
add_library(restitution_core
  src/errors.cpp
  src/version.cpp
  src/chain.cpp
  src/chain_file.cpp
  src/spectrum.cpp
  src/hard_wall.cpp
  src/soft_wall.cpp
  src/md.cpp
  src/collide.cpp
  src/thermal.cpp
  src/exact.cpp
  src/perturbation.cpp
  src/recorders.cpp
  src/schema.cpp
  src/io.cpp
  src/stats.cpp
  src/threads.cpp
  src/checkpoint.cpp
  src/files.cpp
  src/engine/sturm_laguerre.cpp
  src/engine/mode_sums_simd.cpp
  src/engine/modal_state.cpp
  src/engine/modes_engine.cpp
  src/engine/wall_modes.cpp
  src/engine/scaling.cpp
  src/engine/checkpoint_io.cpp
  src/engine/hard_wall_run.cpp
  src/engine/soft_wall_engine.cpp
  src/engine/two_chains.cpp
  src/engine/fft.cpp
  src/engine/nufft.cpp
  src/engine/sinc_kernel.cpp
  src/engine/response_samples.cpp
  src/engine/relaxed_convolution.cpp
  src/engine/convolution_engine.cpp
)
add_library(restitution::core ALIAS restitution_core)
set_target_properties(restitution_core PROPERTIES EXPORT_NAME core OUTPUT_NAME restitution
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(restitution_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:include>)
target_include_directories(restitution_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(restitution_core PRIVATE ${RESTITUTION_WARNINGS})
# The mode loops carry `omp simd` reductions and run their blocks on OpenMP threads for large n.
target_link_libraries(restitution_core PUBLIC OpenMP::OpenMP_CXX)
# nlohmann_json is PUBLIC: io.hpp, an installed header, returns its type.
target_link_libraries(restitution_core PRIVATE PkgConfig::LAPACKE PkgConfig::FFTW3
                      PUBLIC nlohmann_json::nlohmann_json m mvec)

# The fast sums over modes are vectorised with glibc's libmvec sin/cos (declared `omp declare
# simd` in the source); -fno-builtin-* keeps gcc from fusing them into scalar sincos calls.
set(RESTITUTION_SIMD_FLAGS -fno-math-errno -fno-builtin-sin -fno-builtin-cos)
# With RESTITUTION_NATIVE (the presets) the vector loops (mode sums, MD) use this machine's widest
# SIMD and such a binary is not meant for older CPUs; without it they use the x86-64 baseline.
if(RESTITUTION_NATIVE)
  set(RESTITUTION_ARCH_FLAGS -march=native)
endif()
target_compile_options(restitution_core PRIVATE ${RESTITUTION_ARCH_FLAGS})
set_source_files_properties(src/engine/mode_sums_simd.cpp PROPERTIES COMPILE_OPTIONS "${RESTITUTION_SIMD_FLAGS}")

# The front ends (the command line, reproduce's tables, sweeps, the Python bindings, the tests of
# the public face) spend their time in the library, not in their own code: they are compiled at
# -O1, which takes a third less time than -O3 for these template-heavy files (CLI11, nlohmann,
# pybind11) and gives the same numbers (ISO C++ mode: no contraction, no reassociation at any
# level). The library, its kernels and their tests keep -O3. (Not for the sanitizer's or the
# fuzzers' builds, which pick their own levels.)
set(RESTITUTION_FRONT_END_OPT "")
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT RESTITUTION_SANITIZE AND NOT RESTITUTION_FUZZ)
  set(RESTITUTION_FRONT_END_OPT -O1)
endif()

# ---- `restitution reproduce`'s module: the paper's claims, one file per section ----
add_library(restitution_reproduce STATIC
  src/reproduce/claims.cpp
  src/reproduce/rules.cpp
  src/reproduce/rod_model.cpp
  src/reproduce/section2_md.cpp
  src/reproduce/section2_bracketing.cpp
  src/reproduce/asymptote_theory.cpp
  src/reproduce/section3_homogeneous.cpp
  src/reproduce/section3_asymptote.cpp
  src/reproduce/section4_cushioned.cpp
  src/reproduce/section5_soft_wall.cpp
  src/reproduce/section6_remarks.cpp
  src/reproduce/reproduce.cpp
  src/reproduce/beyond.cpp
)
target_compile_options(restitution_reproduce PRIVATE ${RESTITUTION_WARNINGS} ${RESTITUTION_FRONT_END_OPT})
target_include_directories(restitution_reproduce PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(restitution_reproduce PUBLIC restitution::core fmt::fmt)

# Provenance of every result (src/run/provenance.cpp): the commit, refreshed at each build, and
# the compiler and flags.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
string(JOIN " " RESTITUTION_BUILD_FLAGS ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}
       ${RESTITUTION_ARCH_FLAGS})
string(STRIP "${RESTITUTION_BUILD_FLAGS}" RESTITUTION_BUILD_FLAGS)
configure_file(cmake/build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build/build_info.hpp @ONLY)
add_custom_target(restitution_git_hash
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/build/git_hash.hpp -P ${PROJECT_SOURCE_DIR}/cmake/git_hash.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/build/git_hash.hpp
  COMMENT "" VERBATIM)
# ---- the workflows: state points and the solver table (src/run/), sweeps (src/sweep/: the spec
# (toml++), points' identity (SHA-256, OpenSSL), the store (SQLite), its reports) ----
find_package(tomlplusplus CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(restitution_workflows STATIC
  src/run/point.cpp
  src/run/solvers.cpp
  src/run/chain_fields.cpp
  src/run/run_support.cpp
  src/run/hard.cpp
  src/run/hard_records.cpp
  src/run/md.cpp
  src/run/progress_line.cpp
  src/run/provenance.cpp
  src/run/soft.cpp
  src/run/scan.cpp
  src/run/collide.cpp
  src/run/spectrum.cpp
  src/sweep/spec.cpp
  src/run/canonical.cpp
  src/sweep/store.cpp
  src/sweep/report.cpp
  src/sweep/point.cpp
  src/sweep/runner.cpp
  src/sweep/mpi.cpp
)
set_target_properties(restitution_workflows PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(restitution_workflows PRIVATE ${RESTITUTION_WARNINGS} ${RESTITUTION_FRONT_END_OPT})
target_include_directories(restitution_workflows PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(restitution_workflows PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/build)
add_dependencies(restitution_workflows restitution_git_hash)
target_link_libraries(restitution_workflows PUBLIC restitution::core SQLite::SQLite3 fmt::fmt
                      PRIVATE tomlplusplus::tomlplusplus OpenSSL::Crypto)
# MPI (OpenMPI from Debian) for `mpirun ... restitution sweep`; without it a sweep under mpirun
# is refused.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_compile_definitions(restitution_workflows PRIVATE RESTITUTION_HAVE_MPI=1)
  target_link_libraries(restitution_workflows PRIVATE MPI::MPI_CXX)
else()
  message(WARNING "MPI not found (Debian: libopenmpi-dev): sweeps run on local threads only")
endif()

# ---- the command-line tool: build/restitution ----
# The CLI as a library (the executable's main, and the option-parsing fuzzer, link it).
add_library(restitution_cli STATIC
  src/cli/app.cpp
  src/cli/output.cpp
  src/cli/progress.cpp
  src/cli/provenance.cpp
  src/cli/beyond_command.cpp
  src/cli/plotting.cpp
  src/cli/reproduce_command.cpp
  src/cli/schema_command.cpp
  src/cli/solver_command.cpp
  src/cli/sweep_command.cpp
  src/cli/sweep_status.cpp
  src/cli/sweep_export.cpp
  src/cli/sweep_summary.cpp
  src/cli/sweep_merge.cpp
)
target_compile_options(restitution_cli PRIVATE ${RESTITUTION_WARNINGS} ${RESTITUTION_FRONT_END_OPT})
target_include_directories(restitution_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/cli
                           ${CMAKE_CURRENT_BINARY_DIR}/generated/build)
add_dependencies(restitution_cli restitution_git_hash)
target_link_libraries(restitution_cli PUBLIC restitution::core restitution_reproduce
                      restitution_workflows CLI11::CLI11 fmt::fmt)
set_target_properties(restitution_cli restitution_reproduce PROPERTIES
                      POSITION_INDEPENDENT_CODE ON)
add_executable(restitution src/cli/main.cpp)
target_compile_options(restitution PRIVATE ${RESTITUTION_WARNINGS})
target_link_libraries(restitution PRIVATE restitution_cli)
set_target_properties(restitution PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# ---- the Python module `restitution` (pybind11), in build/python ----
# pybind11 uses the Python3 found above (Debian's /usr/bin/python3 with numpy).
find_package(pybind11 CONFIG REQUIRED)
# NO_EXTRAS: no link-time optimisation, whose one serial code generation at the link was the
# longest step of a fresh build; the bindings are not hot (the work is in the library).
pybind11_add_module(restitution_python NO_EXTRAS
  python/module.cpp
  python/bind_chain.cpp
  python/bind_spectrum.cpp
  python/bind_hard_wall.cpp
  python/bind_soft_wall.cpp
  python/bind_md.cpp
  python/bind_collide.cpp
  python/bind_sweep.cpp
  python/bind_points.cpp
)
# The package `restitution` in build/python/restitution: the extension `_core`, the pure-Python
# __init__.py that re-exports it, py.typed, and the stubs stubgen (Debian's mypy) makes from the
# built module.
set(RESTITUTION_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/restitution)
set_target_properties(restitution_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${RESTITUTION_PACKAGE_DIR})
configure_file(python/restitution/__init__.py ${RESTITUTION_PACKAGE_DIR}/__init__.py COPYONLY)
configure_file(python/restitution/py.typed ${RESTITUTION_PACKAGE_DIR}/py.typed COPYONLY)
find_program(RESTITUTION_STUBGEN stubgen)
if(RESTITUTION_STUBGEN)
  add_custom_command(
    OUTPUT ${RESTITUTION_PACKAGE_DIR}/_core.pyi
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
            ${RESTITUTION_STUBGEN} -q -m restitution._core -o ${CMAKE_BINARY_DIR}/python
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/python/fix_stubs.py
            ${RESTITUTION_PACKAGE_DIR}/_core.pyi
    DEPENDS restitution_python ${PROJECT_SOURCE_DIR}/python/fix_stubs.py
    COMMENT "stubgen: restitution/_core.pyi" VERBATIM)
  add_custom_target(restitution_python_stubs ALL DEPENDS ${RESTITUTION_PACKAGE_DIR}/_core.pyi)
else()
  message(WARNING "stubgen (Debian package mypy) not found: no .pyi stubs")
endif()
target_link_libraries(restitution_python PRIVATE restitution::core restitution_workflows)
target_compile_options(restitution_python PRIVATE ${RESTITUTION_FRONT_END_OPT})
set(RESTITUTION_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS restitution_python LIBRARY DESTINATION ${RESTITUTION_PYTHON_INSTALL_DIR}/restitution)
install(FILES ${RESTITUTION_PACKAGE_DIR}/__init__.py ${RESTITUTION_PACKAGE_DIR}/py.typed
        DESTINATION ${RESTITUTION_PYTHON_INSTALL_DIR}/restitution)
if(RESTITUTION_STUBGEN)
  install(FILES ${RESTITUTION_PACKAGE_DIR}/_core.pyi
          DESTINATION ${RESTITUTION_PYTHON_INSTALL_DIR}/restitution)
endif()
# A dist-info beside it, so that importlib.metadata and pip see what cmake --install put there.
configure_file(cmake/METADATA.in ${CMAKE_CURRENT_BINARY_DIR}/dist-info/METADATA @ONLY)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/dist-info/INSTALLER "cmake\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dist-info/METADATA
              ${CMAKE_CURRENT_BINARY_DIR}/dist-info/INSTALLER
        DESTINATION ${RESTITUTION_PYTHON_INSTALL_DIR}/restitution-${PROJECT_VERSION}.dist-info)

# ---- examples: library use, run by the tests ----
add_executable(eta_vs_n examples/eta_vs_n.cpp)
target_link_libraries(eta_vs_n PRIVATE restitution::core)
set_target_properties(eta_vs_n PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)

# ---- benchmarks' helpers (make bench-large), never installed ----
add_executable(far_field_probe EXCLUDE_FROM_ALL bench/far_field_probe.cpp)
target_link_libraries(far_field_probe PRIVATE restitution::core)
target_include_directories(far_field_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# ---- install + export: find_package(restitution) gives restitution::core ----
include(CMakePackageConfigHelpers)
install(TARGETS restitution_core EXPORT restitutionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS restitution RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES scripts/plot_figures.py scripts/plot_beyond.py docs/data/eq16_asymptote.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/restitution)
# The public face only: src/engine/ is the engine room and stays out of the installed tree.
# (points.hpp, the solver table, is the workflows' header: its code is in restitution_workflows,
# which the front ends link and the package does not install.)
install(DIRECTORY include/restitution DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN points.hpp EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/restitution/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/restitution)
install(EXPORT restitutionTargets NAMESPACE restitution::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/restitution)
configure_package_config_file(cmake/restitutionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/restitutionConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/restitution)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/restitutionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
# pkg-config: `pkg-config --cflags --libs restitution` for builds without CMake.
configure_file(cmake/restitution.pc.in ${CMAKE_CURRENT_BINARY_DIR}/restitution.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/restitution.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/restitutionConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/restitutionConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/restitution)

if(RESTITUTION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- fuzzers (make fuzz): the chain-file parser, the command line's option checks, checkpoint
# files and sweep specs ----
if(RESTITUTION_FUZZ)
  add_executable(fuzz_chain_file tests/fuzz/fuzz_chain_file.cpp)
  target_link_libraries(fuzz_chain_file PRIVATE restitution::core)
  target_link_options(fuzz_chain_file PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_options tests/fuzz/fuzz_options.cpp)
  target_include_directories(fuzz_options PRIVATE src/cli)
  target_link_libraries(fuzz_options PRIVATE restitution_cli)
  target_link_options(fuzz_options PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_checkpoint tests/fuzz/fuzz_checkpoint.cpp)
  target_link_libraries(fuzz_checkpoint PRIVATE restitution::core)
  target_link_options(fuzz_checkpoint PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_spec tests/fuzz/fuzz_spec.cpp)
  target_link_libraries(fuzz_spec PRIVATE restitution_workflows)
  target_link_options(fuzz_spec PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_chain_file fuzz_options fuzz_checkpoint fuzz_spec PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

cmake_minimum_required(VERSION 3.18)
project(itsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# System dependencies, from Debian. A missing one stops here, naming its package.
find_package(Eigen3 3.3 NO_MODULE QUIET)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "itsph needs Eigen 3: install the Debian package libeigen3-dev (sudo apt-get install libeigen3-dev)")
endif()
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet-float64)
endif()
if(NOT BULLET_FOUND)
  message(FATAL_ERROR "itsph needs Bullet in double precision (pkg-config module bullet-float64): install the Debian packages libbullet-dev and pkg-config (sudo apt-get install libbullet-dev pkg-config)")
endif()
find_package(OpenMP QUIET COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
  message(FATAL_ERROR "itsph needs OpenMP: install g++ (Debian package g++, which ships libgomp)")
endif()

# The engine, layer by layer (README, "Architecture"). No -march=native: wheels stay
# portable and results reproducible.
add_library(itsph_engine STATIC
  cpp/core/params.cpp
  cpp/neighbors/distance_filter.cpp
  cpp/neighbors/neighbor_grid.cpp
  cpp/neighbors/neighbor_search.cpp
  cpp/neighbors/persistent_lists.cpp
  cpp/neighbors/verlet_lists.cpp
  cpp/sph/fluid_state.cpp
  cpp/sph/boundary.cpp
  cpp/sph/wcsph.cpp
  cpp/sph/dfsph.cpp
  cpp/sph/dfsph_parameters.cpp
  cpp/sph/density_model.cpp
  cpp/sph/released_pressure.cpp
  cpp/stepping/time_stepping.cpp
  cpp/stepping/scheme.cpp
  cpp/stepping/stepping_parameters.cpp
  cpp/stepping/constant_scheme.cpp
  cpp/stepping/global_scheme.cpp
  cpp/stepping/individual_scheme.cpp
  cpp/stepping/individual_binned_scheme.cpp
  cpp/rigid/bullet_world.cpp
  cpp/rigid/body_coupling.cpp
  cpp/rigid/body_log.cpp
  cpp/rigid/mesh_shape.cpp
  cpp/world/world.cpp
  cpp/world/outflow.cpp
  cpp/world/settings.cpp
  cpp/scenes/probe_settings.cpp
  cpp/scenes/scene_setup.cpp
  cpp/scenes/scenes.cpp
  cpp/io/checkpoint.cpp
  cpp/io/probes.cpp
)
target_include_directories(itsph_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_link_libraries(itsph_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE PkgConfig::BULLET)
# No fused multiply-adds made by the compiler: the SIMD paths chosen at run time (AVX-512's
# target includes FMA) must round as the SSE2 and scalar ones do, so every level gives the
# same neighbours and sums.
target_compile_options(itsph_engine PRIVATE -Wall -Wextra -ffp-contract=off)

# The Python extension module itsph._core.
find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core
  cpp/bindings/module.cpp
  cpp/bindings/params_bindings.cpp
  cpp/bindings/kernel_bindings.cpp
  cpp/bindings/world_bindings.cpp
  cpp/bindings/checkpoint_bindings.cpp
  cpp/bindings/probe_bindings.cpp
)
target_link_libraries(_core PRIVATE itsph_engine)

# The C++ unit tests, run by ctest (and by CI after the pip build: scripts/bootstrap.sh test).
option(ITSPH_TESTS "Build the C++ unit tests (tests/cpp)" ON)
if(ITSPH_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

# The benchmark executable.
add_executable(itsph-bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/itsph_bench.cpp)
target_link_libraries(itsph-bench PRIVATE itsph_engine)

if(DEFINED SKBUILD_PROJECT_NAME)
  install(TARGETS _core DESTINATION itsph)
  install(TARGETS itsph-bench DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS itsph-bench DESTINATION bin)
endif()

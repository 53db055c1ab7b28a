# graspforce for C and C++ users: builds the Rust library with cargo, exposes it as the IMPORTED
# targets graspforce::graspforce (shared) and graspforce::graspforce_static, installs a CMake
# package and a pkg-config file, and runs the C, C++/Eigen and Python suites through ctest.
cmake_minimum_required(VERSION 3.16)

# Cargo.toml is the one source of the version.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" _graspforce_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"" LIMIT_COUNT 1)
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" _graspforce_version "${_graspforce_version_line}")
project(graspforce VERSION ${_graspforce_version} LANGUAGES C CXX)

option(GRASPFORCE_BUILD_TESTS "Build and register the C, C++/Eigen and Python tests" ON)
option(GRASPFORCE_BUILD_EXAMPLES "Build the examples (and run them as tests)" ON)
option(GRASPFORCE_SANITIZE "Compile the C/C++ tests and examples with ASan and UBSan" OFF)

if(NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra -Wpedantic -Werror)
if(GRASPFORCE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/GraspforceLibrary.cmake)

install(FILES include/graspforce.h include/graspforce.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
include(cmake/GraspforcePackage.cmake)

if(GRASPFORCE_BUILD_TESTS OR GRASPFORCE_BUILD_EXAMPLES)
  enable_testing()
endif()
if(GRASPFORCE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GRASPFORCE_BUILD_TESTS)
  add_subdirectory(cpp_tests)
  include(cmake/GraspforceTests.cmake)
endif()

# The Rust library, built by cargo, as IMPORTED targets of this build tree.
#
# cargo runs on every build (it is incremental and knows the Rust sources better than CMake);
# its outputs are copied into ${CMAKE_BINARY_DIR}/lib only when their contents change, so C and C++
# targets relink only after a real change. There the shared library gets the file chain an
# installed system library has: libgraspforce.so.X.Y.Z, the soname link libgraspforce.so.X (the
# soname is set by build.rs) and the development link libgraspforce.so.

find_program(CARGO cargo HINTS "$ENV{CARGO_HOME}/bin" "$ENV{HOME}/.cargo/bin")
if(NOT CARGO)
  message(FATAL_ERROR "cargo not found: install Rust (https://rustup.rs) or set -DCARGO=/path/to/cargo")
endif()

set(GRASPFORCE_CARGO_DIR "${CMAKE_BINARY_DIR}/cargo" CACHE PATH
    "cargo --target-dir of the Rust build (build trees may share one)")
set(GRASPFORCE_LIB_DIR "${CMAKE_BINARY_DIR}/lib")
set(GRASPFORCE_SONAME "libgraspforce.so.${PROJECT_VERSION_MAJOR}")
set(GRASPFORCE_SHARED_FILE "libgraspforce.so.${PROJECT_VERSION}")
set(GRASPFORCE_SHARED "${GRASPFORCE_LIB_DIR}/${GRASPFORCE_SHARED_FILE}")
set(GRASPFORCE_STATIC "${GRASPFORCE_LIB_DIR}/libgraspforce.a")
# What a static Rust library needs from the system, as printed by
#   cargo rustc --release --lib --crate-type staticlib -- --print native-static-libs
# (libc itself is implicit).
set(GRASPFORCE_STATIC_SYSTEM_LIBS gcc_s util rt pthread m dl)

add_custom_target(graspforce_cargo ALL
  COMMAND "${CARGO}" build --release --lib --target-dir "${GRASPFORCE_CARGO_DIR}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${GRASPFORCE_LIB_DIR}"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different
          "${GRASPFORCE_CARGO_DIR}/release/libgraspforce.so" "${GRASPFORCE_SHARED}"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different
          "${GRASPFORCE_CARGO_DIR}/release/libgraspforce.a" "${GRASPFORCE_STATIC}"
  COMMAND "${CMAKE_COMMAND}" -E create_symlink "${GRASPFORCE_SHARED_FILE}" "${GRASPFORCE_LIB_DIR}/${GRASPFORCE_SONAME}"
  COMMAND "${CMAKE_COMMAND}" -E create_symlink "${GRASPFORCE_SONAME}" "${GRASPFORCE_LIB_DIR}/libgraspforce.so"
  BYPRODUCTS "${GRASPFORCE_SHARED}" "${GRASPFORCE_STATIC}"
             "${GRASPFORCE_LIB_DIR}/${GRASPFORCE_SONAME}" "${GRASPFORCE_LIB_DIR}/libgraspforce.so"
  WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}"
  COMMENT "cargo build --release (graspforce)"
  USES_TERMINAL
  VERBATIM)

add_library(graspforce::graspforce SHARED IMPORTED GLOBAL)
set_target_properties(graspforce::graspforce PROPERTIES
  IMPORTED_LOCATION "${GRASPFORCE_SHARED}"
  IMPORTED_SONAME "${GRASPFORCE_SONAME}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_SOURCE_DIR}/include")
add_dependencies(graspforce::graspforce graspforce_cargo)

add_library(graspforce::graspforce_static STATIC IMPORTED GLOBAL)
set_target_properties(graspforce::graspforce_static PROPERTIES
  IMPORTED_LOCATION "${GRASPFORCE_STATIC}"
  IMPORTED_LINK_INTERFACE_LANGUAGES C
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_SOURCE_DIR}/include"
  INTERFACE_LINK_LIBRARIES "${GRASPFORCE_STATIC_SYSTEM_LIBS}")
add_dependencies(graspforce::graspforce_static graspforce_cargo)

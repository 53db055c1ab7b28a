# Installs the build in BUILD_DIR into a fresh prefix under WORK_DIR, then builds and runs the
# consumer in SOURCE_DIR against it twice: through find_package(graspforce) (shared, static and
# C++ wrapper) and through `pkg-config --cflags --libs graspforce`.
#   cmake -D BUILD_DIR=... -D SOURCE_DIR=... -D WORK_DIR=... -D C_COMPILER=... -D CXX_COMPILER=... -P run.cmake
set(prefix "${WORK_DIR}/prefix")
set(expected "||f|| = 2.4872326232")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

function(expect_norm)
  run(${ARGN})
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${ARGN} printed:\n${out}\nexpected '${expected}'")
  endif()
  message(STATUS "${ARGN}: ${out}")
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

# find_package(graspforce)
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build" -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
foreach(exe consumer_shared consumer_static consumer_cxx)
  expect_norm("${WORK_DIR}/build/${exe}")
endforeach()

# pkg-config, the installed .pc found through PKG_CONFIG_PATH.
find_program(PKG_CONFIG pkg-config)
if(NOT PKG_CONFIG)
  message(FATAL_ERROR "pkg-config not found")
endif()
file(GLOB pc_dir LIST_DIRECTORIES true "${prefix}/lib*/pkgconfig" "${prefix}/lib/*/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
run(${PKG_CONFIG} --cflags --libs graspforce)
separate_arguments(flags UNIX_COMMAND "${out}")
run(${C_COMPILER} -std=c99 -Wall -Wextra -Wpedantic -Werror "${SOURCE_DIR}/main.c" ${flags} -lm
    -o "${WORK_DIR}/consumer_pkg_config")
run(${PKG_CONFIG} --variable=libdir graspforce)
string(STRIP "${out}" libdir)
set(ENV{LD_LIBRARY_PATH} "${libdir}")
expect_norm("${WORK_DIR}/consumer_pkg_config")

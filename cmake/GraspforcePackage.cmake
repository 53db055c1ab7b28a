# Installation: the library file chain, the CMake package (graspforceConfig.cmake defining the same
# IMPORTED targets as the build tree, on the installed files) and a relocatable pkg-config file.
include(CMakePackageConfigHelpers)

# PROGRAMS: the shared object keeps its execute bits; the links are installed as links.
install(PROGRAMS "${GRASPFORCE_SHARED}" DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES "${GRASPFORCE_LIB_DIR}/${GRASPFORCE_SONAME}" "${GRASPFORCE_LIB_DIR}/libgraspforce.so"
              "${GRASPFORCE_STATIC}"
        DESTINATION ${CMAKE_INSTALL_LIBDIR})

set(GRASPFORCE_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/graspforce")
configure_package_config_file(cmake/graspforceConfig.cmake.in
  "${CMAKE_BINARY_DIR}/graspforceConfig.cmake"
  INSTALL_DESTINATION "${GRASPFORCE_CMAKE_DIR}"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/graspforceConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_BINARY_DIR}/graspforceConfig.cmake" "${CMAKE_BINARY_DIR}/graspforceConfigVersion.cmake"
        DESTINATION "${GRASPFORCE_CMAKE_DIR}")

# The .pc file finds the prefix from its own location, so `cmake --install --prefix` anywhere works.
file(RELATIVE_PATH GRASPFORCE_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" GRASPFORCE_PC_TO_PREFIX "${GRASPFORCE_PC_TO_PREFIX}")
list(JOIN GRASPFORCE_STATIC_SYSTEM_LIBS " -l" GRASPFORCE_PC_PRIVATE_LIBS)
set(GRASPFORCE_PC_PRIVATE_LIBS "-l${GRASPFORCE_PC_PRIVATE_LIBS}")
configure_file(cmake/graspforce.pc.in "${CMAKE_BINARY_DIR}/graspforce.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/graspforce.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

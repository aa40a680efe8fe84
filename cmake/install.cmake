# What `cmake --install build --prefix P` puts in P: the libraries, their public headers, the CMake
# package (find_package(toonamp CONFIG)) and pkg-config files. Components: toonamp (core), io,
# imgui (only when the widgets were built).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TOONAMP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/toonamp)
set(toonamp_installed toonamp)
if(TARGET toonamp_io)
  list(APPEND toonamp_installed toonamp_io)
endif()
if(TARGET toonamp_imgui)
  list(APPEND toonamp_installed toonamp_imgui)
endif()

install(TARGETS ${toonamp_installed} EXPORT toonampTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plugin/include/toonamp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${TOONAMP_GENERATED_INCLUDE}/toonamp/version_config.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/toonamp)
if(TARGET toonamp_io)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/plugin/io/include/toonamp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h")
endif()
if(TARGET toonamp_imgui)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/imgui/include/toonamp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h")
endif()

install(EXPORT toonampTargets NAMESPACE toonamp:: DESTINATION ${TOONAMP_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/toonampConfig.cmake.in
  ${PROJECT_BINARY_DIR}/toonampConfig.cmake INSTALL_DESTINATION ${TOONAMP_CMAKE_DIR})
# 0.x: a minor release may change the API, so only the same MAJOR.MINOR is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/toonampConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/toonampConfig.cmake ${PROJECT_BINARY_DIR}/toonampConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/toonampDependencies.cmake DESTINATION ${TOONAMP_CMAKE_DIR})

# pkg-config: toonamp (the core) and toonamp-io. A static libtoonamp is C++, so a C program
# linking it also needs the C++ runtime: Libs says so; a shared one carries its own.
get_target_property(toonamp_type toonamp TYPE)
if(toonamp_type STREQUAL "STATIC_LIBRARY")
  set(TOONAMP_PC_CXX_LIBS " -lstdc++ -lm")
  set(TOONAMP_PC_CFLAGS "")
else()
  set(TOONAMP_PC_CXX_LIBS "")
  set(TOONAMP_PC_CFLAGS " -DTOONAMP_SHARED")
endif()
# Relocatable: the prefix is found from where the .pc file lies, so `--prefix P` at install time
# (not only CMAKE_INSTALL_PREFIX at configure time) gives a working file.
file(RELATIVE_PATH TOONAMP_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
string(REGEX REPLACE "/$" "" TOONAMP_PC_TO_PREFIX "${TOONAMP_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/toonamp.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/toonamp.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/toonamp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(TARGET toonamp_io)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/toonamp-io.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/toonamp-io.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/toonamp-io.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# How toonamp finds the libraries its public targets link, shared by the build and by the
# installed toonampConfig.cmake so that both name the same targets:
#   toonamp_find_glm([GLOBAL])   -> glm::glm     (GLM's own CMake package, else pkg-config 'glm')
#   toonamp_find_imgui([GLOBAL]) -> imgui::imgui (pkg-config 'imgui'; Debian ships no CMake package)
# Each leaves the target undefined when the library is missing; the caller says what to install.

# toonamp_target_from_pkgconfig(TARGET MODULE [GLOBAL]): TARGET as an imported target over
# pkg-config's MODULE, unless TARGET exists already.
macro(toonamp_target_from_pkgconfig target module)
  if(NOT TARGET ${target})
    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
      pkg_check_modules(toonamp_${module}_pc QUIET IMPORTED_TARGET ${ARGN} ${module})
    endif()
    if(TARGET PkgConfig::toonamp_${module}_pc)
      add_library(${target} INTERFACE IMPORTED ${ARGN})
      set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES PkgConfig::toonamp_${module}_pc)
    endif()
  endif()
endmacro()

macro(toonamp_find_glm)
  if(NOT TARGET glm::glm)
    find_package(glm CONFIG QUIET ${ARGN})
  endif()
  toonamp_target_from_pkgconfig(glm::glm glm ${ARGN})
endmacro()

macro(toonamp_find_imgui)
  toonamp_target_from_pkgconfig(imgui::imgui imgui ${ARGN})
endmacro()

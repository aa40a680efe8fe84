# Outside projects built from scratch against toonamp, as a game's build would use it:
#   consumer.install_static   cmake --install of this build into a temporary prefix (fixture)
#   consumer.build_shared     the libraries alone with BUILD_SHARED_LIBS=ON, installed (fixture)
#   consumer.find_package     find_package(toonamp CONFIG) + the README's example, static and shared
#   consumer.add_subdirectory a parent with its own build type, output folders, warnings, GLM set-up
#   consumer.pkg_config       the README's example built with pkg-config alone
#   consumer.exports          a shared library exports only toonamp_ and toonamp::
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(static_prefix ${work}/static-prefix)
set(shared_prefix ${work}/shared-prefix)
set(TOONAMP_SHARED_PREFIX ${shared_prefix} PARENT_SCOPE)  # the LÖVE example loads its libtoonamp.so
set(generator_args --build-generator ${CMAKE_GENERATOR})
if(CMAKE_MAKE_PROGRAM)
  list(APPEND generator_args --build-makeprogram ${CMAKE_MAKE_PROGRAM})
endif()
set(launcher_args "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(launcher_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER})
endif()

file(WRITE ${work}/install_static.cmake "
execute_process(COMMAND \${CMAKE_COMMAND} -E rm -rf ${static_prefix})
execute_process(COMMAND \${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${static_prefix} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR \"cmake --install ${PROJECT_BINARY_DIR}: failed (\${rc})\")
endif()
")
add_test(NAME consumer.install_static COMMAND ${CMAKE_COMMAND} -P ${work}/install_static.cmake)
set_tests_properties(consumer.install_static PROPERTIES FIXTURES_SETUP consumer_static LABELS consumer)

# The shared build: configure, build and install the libraries alone.
file(WRITE ${work}/build_shared.cmake "
execute_process(COMMAND \${CMAKE_COMMAND} -E rm -rf ${work}/shared-build ${shared_prefix})
foreach(step
    \"-S;${PROJECT_SOURCE_DIR};-B;${work}/shared-build;-G;${CMAKE_GENERATOR};-DCMAKE_BUILD_TYPE=Release;-DBUILD_SHARED_LIBS=ON;-DTOONAMP_BUILD_ENGINE=OFF;-DTOONAMP_BUILD_IMGUI=OFF;-DTOONAMP_BUILD_TESTS=OFF;${launcher_args}\"
    \"--build;${work}/shared-build\"
    \"--install;${work}/shared-build;--prefix;${shared_prefix}\")
  execute_process(COMMAND \${CMAKE_COMMAND} \${step} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR \"cmake \${step}: failed (\${rc})\")
  endif()
endforeach()
")
add_test(NAME consumer.build_shared COMMAND ${CMAKE_COMMAND} -P ${work}/build_shared.cmake)
set_tests_properties(consumer.build_shared PROPERTIES FIXTURES_SETUP consumer_shared LABELS consumer TIMEOUT 1200)

foreach(kind static shared)
  add_test(NAME consumer.find_package_${kind}
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/find_package ${work}/find_package_${kind}
      ${generator_args} --build-noclean
      --build-options -DCMAKE_PREFIX_PATH=${${kind}_prefix} -DTOONAMP_README=${PROJECT_SOURCE_DIR}/README.md
        -DTOONAMP_EXPECTED_VERSION=${PROJECT_VERSION} ${launcher_args}
      --test-command ${work}/find_package_${kind}/readme_example)
  set_tests_properties(consumer.find_package_${kind} PROPERTIES FIXTURES_REQUIRED consumer_${kind} LABELS consumer
    PASS_REGULAR_EXPRESSION "readme example OK \\(toonamp ${PROJECT_VERSION}\\)")
endforeach()

add_test(NAME consumer.add_subdirectory
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory ${work}/add_subdirectory
    ${generator_args} --build-noclean
    --build-options -DTOONAMP_SOURCE=${PROJECT_SOURCE_DIR} ${launcher_args}
    --test-command ${work}/add_subdirectory/game-bin/readme_example)
set_tests_properties(consumer.add_subdirectory PROPERTIES LABELS consumer TIMEOUT 1200
  PASS_REGULAR_EXPRESSION "readme example OK \\(toonamp ${PROJECT_VERSION}\\)")

add_test(NAME consumer.pkg_config
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pkg_config.sh ${static_prefix} ${PROJECT_SOURCE_DIR} ${work}/pkg_config)
set_tests_properties(consumer.pkg_config PROPERTIES FIXTURES_REQUIRED consumer_static LABELS consumer
  PASS_REGULAR_EXPRESSION "readme example OK \\(toonamp ${PROJECT_VERSION}\\)")

add_test(NAME consumer.exports COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exports.sh ${shared_prefix})
set_tests_properties(consumer.exports PROPERTIES FIXTURES_REQUIRED consumer_shared LABELS consumer)

if(TARGET toonamp_imgui)
  add_test(NAME consumer.imgui_overlay
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/imgui ${work}/imgui
      ${generator_args} --build-noclean
      --build-options -DCMAKE_PREFIX_PATH=${static_prefix} ${launcher_args}
      --test-command ${work}/imgui/overlay)
  set_tests_properties(consumer.imgui_overlay PROPERTIES FIXTURES_REQUIRED consumer_static LABELS consumer
    PASS_REGULAR_EXPRESSION "overlay OK")
endif()

# Bullet adapter (issue 5). Built only when Debian's libbullet-dev (float64) is found.
if(NOT BULLET_FOUND)
  message(STATUS "subsim: bullet-float64 not found (libbullet-dev) - engine_bullet is skipped")
  return()
endif()
message(STATUS "subsim: Bullet ${BULLET_VERSION} (float64) found - building the Bullet adapter")

# The C++ translation units (world helper, dispatcher, sub, floater) behind one C header.
# PkgConfig::BULLET carries -DBT_USE_DOUBLE_PRECISION (INTERFACE_COMPILE_OPTIONS) to everything
# that links it; an imported target's include directory is SYSTEM (-isystem), so Bullet's own
# headers' warnings do not count against -Werror.
add_library(subsim_bullet
  src/bullet_world.cpp
  src/bullet_dispatch.cpp
  src/bullet_sub.cpp
  src/bullet_floater.cpp
)
add_library(subsim::bullet ALIAS subsim_bullet)
target_include_directories(subsim_bullet
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(subsim_bullet PUBLIC subsim::common PkgConfig::BULLET)

if(SUBSIM_BUILD_TESTS)
  enable_testing()
  add_executable(test_bullet tests/test_bullet.c ${PROJECT_SOURCE_DIR}/tests/engine_motion.c)
  target_include_directories(test_bullet PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_bullet PRIVATE subsim::bullet subsim::runner)   # + the runner layer's backend
  add_test(NAME bullet COMMAND test_bullet)
  set_tests_properties(bullet PROPERTIES LABELS bullet TIMEOUT 600)
  add_executable(test_bullet_floater tests/test_bullet_floater.c)
  target_include_directories(test_bullet_floater PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_bullet_floater PRIVATE subsim::bullet)
  add_test(NAME bullet_floater COMMAND test_bullet_floater)
  set_tests_properties(bullet_floater PROPERTIES LABELS "bullet;scene" TIMEOUT 600)
  add_executable(test_bullet_scene tests/test_bullet_scene.c ${PROJECT_SOURCE_DIR}/tests/engine_motion.c)
  target_include_directories(test_bullet_scene PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_bullet_scene PRIVATE subsim::bullet)
  add_test(NAME bullet_scene COMMAND test_bullet_scene)   # joints on the hull
  set_tests_properties(bullet_scene PROPERTIES LABELS "bullet;scene" TIMEOUT 600)
  # the public headers compile as C (no C++ type leaks out)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bullet_headers_c.c.in
       "#include \"subsim/bullet.h\"\nint main(void) { return ss_default_bullet_def().adapter.convex_sides == 24 ? 0 : 1; }\n")
  configure_file(${CMAKE_CURRENT_BINARY_DIR}/bullet_headers_c.c.in ${CMAKE_CURRENT_BINARY_DIR}/bullet_headers_c.c COPYONLY)
  add_executable(test_bullet_headers_c ${CMAKE_CURRENT_BINARY_DIR}/bullet_headers_c.c)
  target_link_libraries(test_bullet_headers_c PRIVATE subsim::bullet)
  add_test(NAME bullet_headers_c COMMAND test_bullet_headers_c)
  set_tests_properties(bullet_headers_c PROPERTIES LABELS bullet)
  add_test(NAME bullet_long COMMAND test_bullet long)   # 10 simulated minutes at 1 ms
  set_tests_properties(bullet_long PROPERTIES LABELS "bullet;slow" TIMEOUT 600)
endif()

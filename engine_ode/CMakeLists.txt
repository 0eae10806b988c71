# ODE adapter (issue 4). Built only when Debian's libode-dev is found.
if(NOT ODE_FOUND)
  message(STATUS "subsim: ODE not found (libode-dev) - engine_ode is skipped")
  return()
endif()
message(STATUS "subsim: ODE ${ODE_VERSION} found - building the ODE adapter")

add_library(subsim_ode
  src/subsim_ode.c
  src/subsim_ode_floater.c
)
add_library(subsim::ode ALIAS subsim_ode)
target_include_directories(subsim_ode
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(subsim_ode PUBLIC subsim::common PkgConfig::ODE)

if(SUBSIM_BUILD_TESTS)
  enable_testing()
  add_executable(test_ode tests/test_ode.c ${PROJECT_SOURCE_DIR}/tests/engine_motion.c)
  target_include_directories(test_ode PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_ode PRIVATE subsim::ode subsim::runner)   # + the runner layer's backend
  add_test(NAME ode COMMAND test_ode)
  set_tests_properties(ode PROPERTIES LABELS ode TIMEOUT 600)
  add_executable(test_ode_floater tests/test_ode_floater.c)
  target_include_directories(test_ode_floater PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_ode_floater PRIVATE subsim::ode)
  add_test(NAME ode_floater COMMAND test_ode_floater)
  set_tests_properties(ode_floater PROPERTIES LABELS "ode;scene" TIMEOUT 600)
  add_executable(test_ode_scene tests/test_ode_scene.c ${PROJECT_SOURCE_DIR}/tests/engine_motion.c)
  target_include_directories(test_ode_scene PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_ode_scene PRIVATE subsim::ode)
  add_test(NAME ode_scene COMMAND test_ode_scene)   # joints on the hull
  set_tests_properties(ode_scene PROPERTIES LABELS "ode;scene" TIMEOUT 600)
  # the adapter's public headers compile as C++ too
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ode_headers_cxx.cpp.in
       "#include \"subsim/ode.h\"\n#include \"subsim/ode_floater.h\"\nint main() { return 0; }\n")
  configure_file(${CMAKE_CURRENT_BINARY_DIR}/ode_headers_cxx.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/ode_headers_cxx.cpp COPYONLY)
  add_executable(test_ode_headers_cxx ${CMAKE_CURRENT_BINARY_DIR}/ode_headers_cxx.cpp)
  target_link_libraries(test_ode_headers_cxx PRIVATE subsim::ode)
  add_test(NAME ode_headers_cxx COMMAND test_ode_headers_cxx)
  set_tests_properties(ode_headers_cxx PROPERTIES LABELS ode)
  add_test(NAME ode_long COMMAND test_ode long)   # 10 simulated minutes at 1 ms
  set_tests_properties(ode_long PROPERTIES LABELS "ode;slow" TIMEOUT 600)
endif()

# Engine-independent penetration ruler on libccd (issue 4). Built only when libccd is found.
if(NOT CCD_FOUND)
  message(STATUS "subsim: libccd not found - contact/ (the penetration ruler) is skipped")
  return()
endif()

add_library(subsim_contact src/ruler.c)
add_library(subsim::contact ALIAS subsim_contact)
target_include_directories(subsim_contact
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# libccd stays behind the C API (no ccd type in subsim_contact.h)
target_link_libraries(subsim_contact PUBLIC m PRIVATE PkgConfig::CCD)

if(SUBSIM_BUILD_TESTS)
  enable_testing()
  add_executable(test_ruler tests/test_ruler.c)
  target_include_directories(test_ruler PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_ruler PRIVATE subsim::contact)
  add_test(NAME contact_ruler COMMAND test_ruler)
  set_tests_properties(contact_ruler PROPERTIES LABELS contact)
endif()

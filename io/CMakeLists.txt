# subsim_io: file formats, beside the CLI (never in common/). Scenario files through libyaml;
# src/results_dir.c: the atomic results directory; src/csv.c: the CSV tables; src/plots.c, src/gnuplot.c: the
# plots (gnuplot started without a shell, every string quoted);
# the key table in src/scenario_keys.c also generates docs/scenario-format.md.
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)

add_library(subsim_io
  src/scenario_io.c
  src/scenario_keys.c
  src/scenario_write.c
  src/scenario_find.c
  src/gnuplot.c
  src/plots.c
  src/results_dir.c
  src/csv.c
)
add_library(subsim::io ALIAS subsim_io)
target_include_directories(subsim_io
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
# libyaml and jansson stay behind the C API (no yaml or jansson type in the headers)
target_link_libraries(subsim_io PUBLIC subsim::common PRIVATE PkgConfig::YAML PkgConfig::JANSSON)

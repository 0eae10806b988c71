# Benchmarks: the code behind `subsim bench ...` (machine-readable JSON), and a `bench` target
# that writes the results into the build tree: build/bench/*.json.
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
add_library(subsim_bench STATIC bench_tank.c bench_scenario.c bench_scene.c)
target_include_directories(subsim_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# every engine through the runner layer (the scene benchmark too: its copies, subsim/runner.h)
target_link_libraries(subsim_bench PUBLIC subsim::common subsim::io subsim::runner PkgConfig::JANSSON)

add_custom_target(bench
  COMMAND $<TARGET_FILE:subsim> bench tank --json > ${CMAKE_CURRENT_BINARY_DIR}/tank.json
  COMMAND $<TARGET_FILE:subsim> bench scenario ${PROJECT_SOURCE_DIR}/scenarios/bb2_emergency_rise.yaml --json > ${CMAKE_CURRENT_BINARY_DIR}/scenario_bb2_emergency_rise.json
  COMMAND ${CMAKE_COMMAND} -E echo "wrote ${CMAKE_CURRENT_BINARY_DIR}/tank.json and scenario_bb2_emergency_rise.json"
  DEPENDS subsim
  USES_TERMINAL
  COMMENT "Running the tank benchmark")

# engine runs of the same scenario when the adapters are built (targets defined later: use the
# generator expression on the CLI only)
add_custom_target(bench_engines
  COMMAND $<TARGET_FILE:subsim> bench scenario ${PROJECT_SOURCE_DIR}/scenarios/bb2_emergency_rise.yaml --engine ode --json > ${CMAKE_CURRENT_BINARY_DIR}/scenario_bb2_emergency_rise_ode.json
  COMMAND $<TARGET_FILE:subsim> bench scenario ${PROJECT_SOURCE_DIR}/scenarios/bb2_emergency_rise.yaml --engine bullet --json > ${CMAKE_CURRENT_BINARY_DIR}/scenario_bb2_emergency_rise_bullet.json
  COMMAND $<TARGET_FILE:subsim> bench scene --engine ode --json > ${CMAKE_CURRENT_BINARY_DIR}/scene_ode.json
  COMMAND $<TARGET_FILE:subsim> bench scene --engine bullet --json > ${CMAKE_CURRENT_BINARY_DIR}/scene_bullet.json
  DEPENDS subsim
  USES_TERMINAL
  COMMENT "Benchmarking the ODE and Bullet adapters (needs both built)")

# subsim sweep: overhead against a solo run, 1/2 local workers, 1/2 MPI ranks, the coordinator's
# cost (the driver is apps/cmd_sweep.c, calling into sweep/; docs/sweep.md)
add_custom_target(bench_sweep
  COMMAND $<TARGET_FILE:subsim> bench sweep ${PROJECT_SOURCE_DIR}/scenarios/bb2_emergency_rise.yaml --json > ${CMAKE_CURRENT_BINARY_DIR}/sweep.json
  COMMAND ${CMAKE_COMMAND} -E echo "wrote ${CMAKE_CURRENT_BINARY_DIR}/sweep.json"
  DEPENDS subsim
  USES_TERMINAL
  COMMENT "Benchmarking subsim sweep")

# CTest suite. One executable per area, labelled: `ctest -L common` needs no engine.
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)

function(subsim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(test_${name} ${T_SOURCES})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                             ${PROJECT_SOURCE_DIR}/common/src)
  target_link_libraries(test_${name} PRIVATE ${T_LIBS})
  add_test(NAME ${name} COMMAND test_${name} ${T_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT 600)
endfunction()

subsim_test(tank_cells SOURCES test_tank_cells.c LIBS subsim::common LABELS common)
subsim_test(tank_exact SOURCES test_tank_exact.c LIBS subsim::common LABELS common)
subsim_test(tank_wall SOURCES test_tank_wall.c LIBS subsim::common LABELS common)
subsim_test(hull SOURCES test_hull.c LIBS subsim::common LABELS common)
subsim_test(massprops SOURCES test_massprops.c LIBS subsim::common LABELS common)
subsim_test(blow SOURCES test_blow.c LIBS subsim::common LABELS common)
subsim_test(adapter SOURCES test_adapter.c LIBS subsim::common LABELS common)
subsim_test(guard SOURCES test_guard.c LIBS subsim::common m LABELS common)
subsim_test(hydro SOURCES test_hydro.c LIBS subsim::common LABELS common)
subsim_test(floater SOURCES test_floater.c LIBS subsim::common LABELS "common;scene")
subsim_test(sim SOURCES test_sim.c LIBS subsim::common LABELS "common;slow")
add_test(NAME sim_quick COMMAND test_sim quick)
set_tests_properties(sim_quick PROPERTIES LABELS common TIMEOUT 600)

# Public headers compile as C11 and as C++ (pedantic, warnings as errors).
file(GLOB SUBSIM_PUBLIC_HEADERS ${PROJECT_SOURCE_DIR}/common/include/subsim/*.h)
set(HDR_C ${CMAKE_CURRENT_BINARY_DIR}/headers_c.c)
set(HDR_CXX ${CMAKE_CURRENT_BINARY_DIR}/headers_cxx.cpp)
set(HDR_BODY "")
foreach(h ${SUBSIM_PUBLIC_HEADERS})
  get_filename_component(hn ${h} NAME)
  string(APPEND HDR_BODY "#include \"subsim/${hn}\"\n")
endforeach()
file(WRITE ${HDR_C}.in "${HDR_BODY}int main(void) { return 0; }\n")
file(WRITE ${HDR_CXX}.in "${HDR_BODY}int main() { return 0; }\n")
configure_file(${HDR_C}.in ${HDR_C} COPYONLY)
configure_file(${HDR_CXX}.in ${HDR_CXX} COPYONLY)
add_executable(test_headers_c ${HDR_C})
add_executable(test_headers_cxx ${HDR_CXX})
target_link_libraries(test_headers_c PRIVATE subsim::common)
target_link_libraries(test_headers_cxx PRIVATE subsim::common)
add_test(NAME headers_c COMMAND test_headers_c)
add_test(NAME headers_cxx COMMAND test_headers_cxx)
set_tests_properties(headers_c headers_cxx PROPERTIES LABELS common)

subsim_test(scenario_io SOURCES test_scenario_io.c LIBS subsim::io LABELS io
            ARGS ${PROJECT_SOURCE_DIR}/docs/scenario-format.md)

subsim_test(compare SOURCES test_compare.c LIBS PkgConfig::JANSSON LABELS cli
            ARGS $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR})
# contact scenarios (ice, seabed): the engines against each other, contact statistics
add_test(NAME compare_contact COMMAND test_compare $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR} contact)
set_tests_properties(compare_contact PROPERTIES LABELS cli TIMEOUT 600)

# The CLI contract: JSON fields, exit codes, messages, validation numbers.
subsim_test(cli SOURCES test_cli.c LIBS PkgConfig::JANSSON LABELS cli
            ARGS $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR})

# issue 14: the viewer. files: scene.json, view.html, subsim view/export errors; gltf: the .glb
# against the glTF 2.0 rules; gltf_validator: the Khronos validator from npm (skipped without
# npm or network); browser: headless Chromium on view.html (skipped without a browser).
add_executable(test_viewer test_viewer.c)
target_include_directories(test_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_viewer PRIVATE PkgConfig::JANSSON m)
foreach(mode files gltf validator browser)
  set(tname viewer_${mode})
  if(mode STREQUAL "validator")
    set(tname viewer_gltf_validator)
  endif()
  add_test(NAME ${tname} COMMAND test_viewer ${mode} $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(${tname} PROPERTIES LABELS "viewer;cli" TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()

# robustness (no global state, no allocation in a step, CLI determinism, output
# safety, numerics, extreme cases; the libFuzzer target of the scenario loader under clang)
find_package(Threads REQUIRED)
subsim_test(robust_threads SOURCES test_robust_threads.c LIBS subsim::common Threads::Threads
            LABELS "common;robust")
subsim_test(robust_alloc SOURCES test_robust_alloc.c LIBS subsim::common m LABELS "common;robust")
# every public function of common/ with NULL / invalid arguments (table-driven, a crash fails its row)
subsim_test(robust_api SOURCES test_robust_api.c LIBS subsim::common m LABELS "common;robust")
subsim_test(robust_cli SOURCES test_robust_cli.c LIBS PkgConfig::JANSSON m LABELS "cli;robust"
            ARGS $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR})
# issue 15: output safety (no shell, payloads in every string and path, no data lost, concurrent
# commits, path limits, a full disk while plotting)
subsim_test(output_safety SOURCES test_output_safety.c LIBS subsim::io LABELS "cli;robust"
            ARGS $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR})
# issues 14.4 and 15.11: the plots that compare (difference panels, guide slopes, markers, colours,
# legends, titles, tank names, contact force and obstacles), the contact console line, RK4's order
# at the ground truth's accuracy, scenario-keys' description column
subsim_test(plots SOURCES test_plots.c LIBS subsim::io LABELS cli
            ARGS $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR})
# The fuzz targets' seed corpora replayed without libFuzzer (any compiler): regression tests of
# the normal suite, so they also run under ASan/UBSan and valgrind.
foreach(ft scenario cli)
  add_executable(replay_${ft} fuzz/replay.c fuzz/fuzz_${ft}.c)
  set_target_properties(replay_${ft} PROPERTIES C_STANDARD 11)
endforeach()
target_link_libraries(replay_scenario PRIVATE subsim::io)
target_link_libraries(replay_cli PRIVATE subsim_cli_args)
add_test(NAME fuzz_scenario_corpus COMMAND replay_scenario ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
add_test(NAME fuzz_cli_corpus COMMAND replay_cli ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_cli)
set_tests_properties(fuzz_scenario_corpus fuzz_cli_corpus PROPERTIES LABELS "robust" TIMEOUT 600)

# The libFuzzer targets: the scenario loader and the --set parser (fuzz_scenario), the CLI option
# parsers (fuzz_cli). clang only, with -DSUBSIM_FUZZ=ON (tests/fuzz/run.sh configures its own
# tree with clang and instruments the libraries too; scripts/test.sh runs it). `ctest -L fuzz`
# then runs each for 30 s over its checked-in seed corpus.
option(SUBSIM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(SUBSIM_FUZZ)
  if(CMAKE_C_COMPILER_ID STREQUAL "Clang")
    set(FUZZ_LIB_scenario subsim::io)
    set(FUZZ_LIB_cli subsim_cli_args)
    set(FUZZ_CORPUS_scenario ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
    set(FUZZ_CORPUS_cli ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_cli)
    foreach(ft scenario cli)
      add_executable(fuzz_${ft} fuzz/fuzz_${ft}.c)
      target_link_libraries(fuzz_${ft} PRIVATE ${FUZZ_LIB_${ft}})
      target_compile_options(fuzz_${ft} PRIVATE -fsanitize=fuzzer,address,undefined
                             -fno-sanitize-recover=all -fno-omit-frame-pointer)
      target_link_options(fuzz_${ft} PRIVATE -fsanitize=fuzzer,address,undefined)
      set(FUZZ_WORK ${CMAKE_CURRENT_BINARY_DIR}/fuzz-ctest-${ft})
      add_test(NAME fuzz_${ft}_smoke
               COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                       UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
                       sh -c "rm -rf '${FUZZ_WORK}' && mkdir -p '${FUZZ_WORK}/corpus' && exec \"$0\" -max_total_time=30 -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 -artifact_prefix='${FUZZ_WORK}/' '${FUZZ_WORK}/corpus' '${FUZZ_CORPUS_${ft}}'"
                       $<TARGET_FILE:fuzz_${ft}>)
      set_tests_properties(fuzz_${ft}_smoke PROPERTIES LABELS "fuzz;robust" TIMEOUT 300)
    endforeach()
  else()
    message(WARNING "SUBSIM_FUZZ needs clang (libFuzzer); the C compiler is ${CMAKE_C_COMPILER_ID}: "
                    "no fuzz target (use tests/fuzz/run.sh)")
  endif()
endif()

# The runner layer's API: ss_runner_run with an observer, counts, stop, bad input, bodies' poses,
# copies (two boats 1 km apart in one world as each alone, bit for bit; ode and bullet)
subsim_test(runner SOURCES test_runner.c LIBS subsim::runner subsim::io LABELS runner ARGS ${PROJECT_SOURCE_DIR})

# Through the runner layer, on every contact backend built in: scene scenarios (ice_floes,
# tethered_buoy) and the contact scenarios (ice_surfacing, seabed_liftoff)
if(TARGET subsim::ode OR TARGET subsim::bullet)
  subsim_test(scene SOURCES test_scene.c LIBS subsim::runner subsim::io LABELS scene ARGS ${PROJECT_SOURCE_DIR})
  add_executable(test_contact test_contact.c)
  target_include_directories(test_contact PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_contact PRIVATE SUBSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_contact PRIVATE subsim::runner subsim::io)
  add_test(NAME contact_law COMMAND test_contact law)   # the law: convergence in dt, engine agreement
  set_tests_properties(contact_law PROPERTIES LABELS contact TIMEOUT 600)
  foreach(eng ode bullet)
    if(TARGET subsim::${eng})
      add_test(NAME contact_${eng} COMMAND test_contact ${eng})   # ice_surfacing.yaml, seabed_liftoff.yaml
      set_tests_properties(contact_${eng} PROPERTIES LABELS "${eng};contact" TIMEOUT 600)
    endif()
  endforeach()
endif()
# the runner layer's C API with NULL handles (table-driven, a crash fails its row)
add_executable(test_robust_engine_api test_robust_engine_api.c)
target_include_directories(test_robust_engine_api PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_robust_engine_api PRIVATE subsim::runner subsim::common m)
add_test(NAME robust_engine_api COMMAND test_robust_engine_api)
set_tests_properties(robust_engine_api PROPERTIES LABELS robust TIMEOUT 120)
# malformed scenario files through `subsim run` and `subsim validate`, table-driven
subsim_test(robust_input SOURCES test_robust_input.c LABELS "cli;robust" ARGS $<TARGET_FILE:subsim>)
# issue 11: the default BB2 boat (balance, surfaced stability, the rise's validity, t = 0 identity
# of the conditions, cross-flow at 90 deg, apparent gravity), against independent calculations
subsim_test(boat SOURCES test_boat.c LIBS subsim::io LABELS common ARGS ${PROJECT_SOURCE_DIR})

# issue 13: subsim sweep (local workers, resume after SIGKILL, failures as rows, bad files)
subsim_test(sweep SOURCES test_sweep.c LIBS PkgConfig::JANSSON m LABELS "cli;sweep"
            ARGS $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_work)
if(SUBSIM_WITH_MPI AND MPIEXEC_EXECUTABLE)
  # mpirun -n 3 against one process. Labelled slow although it takes seconds: it starts
  # OpenMPI's launcher and daemons (third-party) that are not meant to run under memcheck or
  # ASan, and scripts/memcheck.sh and the ASan tree leave slow tests out.
  add_test(NAME sweep_mpi COMMAND test_sweep $<TARGET_FILE:subsim> ${PROJECT_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi_work mpi ${MPIEXEC_EXECUTABLE})
  set_tests_properties(sweep_mpi PROPERTIES LABELS "cli;sweep;mpi;slow" TIMEOUT 600)
endif()

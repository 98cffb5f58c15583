# libFuzzer targets: tests/fuzz/README.md. Each harness defines LLVMFuzzerTestOneInput.
#  - every build: fuzz-replay-<target>, the harness with a small main() that feeds it every file
#    of tests/fuzz/corpus/<target>/ and tests/fuzz/regressions/<target>/, as ctest
#    fuzz.replay_<target> (a crash found once stays a test);
#  - FDI_FUZZ=ON (clang, cmake/FdiFuzz.cmake): fuzz_<target>, the harness linked with libFuzzer
#    (scripts/run-fuzz.sh builds and runs them).
set(FDI_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set(FDI_FUZZ_TARGETS config group_monitor cdr)
set(fdi_fuzz_libs_config fdi::service_config fdi_scenario_config fdi_experiment_config fdi_attitude_config fdi::recording)
set(fdi_fuzz_libs_group_monitor fdi::config fdi::plugin_host fdi::runtime)
set(fdi_fuzz_libs_cdr fdi_service_dds)
set(fdi_fuzz_plugins_group_monitor fdi_strategy_aux_sensor fdi_strategy_parity_glr fdi_strategy_imu_array)
set(fdi_fuzz_plugins_cdr fdi_strategy_aux_sensor fdi_strategy_imu_array)

foreach(t ${FDI_FUZZ_TARGETS})
  set(kinds replay)
  if(FDI_FUZZ)
    list(APPEND kinds fuzz)
  endif()
  foreach(kind ${kinds})
    if(kind STREQUAL "fuzz")
      set(exe fuzz_${t})
      add_executable(${exe} ${FDI_FUZZ_DIR}/fuzz_${t}.cpp)
      target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    else()
      set(exe fuzz-replay-${t})
      add_executable(${exe} ${FDI_FUZZ_DIR}/fuzz_${t}.cpp ${FDI_FUZZ_DIR}/replay_main.cpp)
    endif()
    target_link_libraries(${exe} PRIVATE ${fdi_fuzz_libs_${t}})
    target_compile_definitions(${exe} PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    fdi_set_warnings(${exe})
    if(fdi_fuzz_plugins_${t})
      add_dependencies(${exe} ${fdi_fuzz_plugins_${t}})
    endif()
  endforeach()
  add_test(NAME fuzz.replay_${t}
    COMMAND fuzz-replay-${t} ${FDI_FUZZ_DIR}/corpus/${t} ${FDI_FUZZ_DIR}/regressions/${t})
  set_tests_properties(fuzz.replay_${t} PROPERTIES TIMEOUT 120)
endforeach()

# The seed generator for the cdr corpus (run by hand once; tests/fuzz/README.md).
add_executable(fuzz-make-cdr-corpus EXCLUDE_FROM_ALL ${FDI_FUZZ_DIR}/make_cdr_corpus.cpp)
target_link_libraries(fuzz-make-cdr-corpus PRIVATE fdi::idl)
fdi_set_warnings(fuzz-make-cdr-corpus)

# FDI_SANITIZE=ON instruments every target with ASan + UBSan and makes UB fatal. -O0 -g1: half
# the compile time of -O1 -g (measured on 2 cores: the whole tree 5 min 40 s instead of 11 min 9 s,
# its tests 6 min instead of 4, the Monte Carlo CLI runs left to the release build), with file
# and line in every report (-g1: line tables).
if(FDI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O0 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# FDI_SANITIZE_THREAD=ON instruments every target with ThreadSanitizer (scripts/run-tsan.sh runs
# the DDS tests with it; suppressions: tests/integration/tsan_fastdds.supp). TSan cannot be
# combined with ASan, hence exclusive with FDI_SANITIZE.
option(FDI_SANITIZE_THREAD "Build with ThreadSanitizer (exclusive with FDI_SANITIZE)" OFF)
if(FDI_SANITIZE_THREAD)
  if(FDI_SANITIZE)
    message(FATAL_ERROR "FDI_SANITIZE_THREAD and FDI_SANITIZE are exclusive (TSan cannot run with ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -O1 -g1)  # -O1: the timed DDS tests run fast enough; -g1: line tables
  add_link_options(-fsanitize=thread)
  # Fast DDS's timed mutexes made visible to TSan (why: cmake/tsan/mutex_clocklock.cpp), in
  # every executable of the build.
  add_library(fdi_tsan_clocklock OBJECT ${CMAKE_CURRENT_LIST_DIR}/tsan/mutex_clocklock.cpp)
  link_libraries("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:fdi_tsan_clocklock>")
endif()

# FDI_FUZZ=ON: a libFuzzer build (clang only). Every target gets coverage instrumentation plus
# ASan and UBSan (UB fatal); tests/fuzz/fuzz.cmake then links the fuzz_<target> executables with
# libFuzzer's main. scripts/run-fuzz.sh configures and runs it (build/fuzz). Without the option,
# the same harnesses build as regression replayers (fuzz.replay_<target>) in every build.
option(FDI_FUZZ "Build the libFuzzer targets (tests/fuzz/; needs clang)" OFF)
if(FDI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FDI_FUZZ=ON needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: configure a fresh build "
                        "directory with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (or use scripts/run-fuzz.sh)")
  endif()
  if(FDI_SANITIZE)
    message(FATAL_ERROR "FDI_FUZZ=ON already instruments with ASan and UBSan: leave FDI_SANITIZE off")
  endif()
  # -O1: fuzzing wants executions per second (a Debug build: asserts, Eigen's index checks on); -g1: line tables
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

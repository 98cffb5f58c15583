# Writes OUT from IN with FDI_GIT_REVISION = `git describe --always --dirty` of SRC, or "unknown"
# when SRC is not the top of a git checkout (a tarball, even one unpacked inside another repo).
# configure_file rewrites OUT only when the text changes: one small file rebuilt when HEAD moves.
set(FDI_GIT_REVISION unknown)
find_program(GIT_EXECUTABLE git)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SRC} rev-parse --show-toplevel OUTPUT_VARIABLE top
                  RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0)
    file(REAL_PATH "${top}" top)
    file(REAL_PATH "${SRC}" src)
  endif()
  if(rc EQUAL 0 AND top STREQUAL src)
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SRC} describe --always --dirty OUTPUT_VARIABLE rev
                    RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(rc EQUAL 0 AND NOT rev STREQUAL "")
      set(FDI_GIT_REVISION "${rev}")
    endif()
  endif()
endif()
configure_file(${IN} ${OUT} @ONLY)

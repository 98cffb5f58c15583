# fdi_add_dds_test(NAME <test> SCRIPT <script> DOMAIN <id> [<id>...]
#                  [ARGS <arg>...] [COMMAND_ARGS <arg>...] [TIMEOUT <s>] [SERIAL] [NETNS]
#                  [LABELS <label>...])
#
# One test that runs processes over DDS: `bash <script> <build dir> <configs dir> <first domain>
# <ARGS...>` (COMMAND_ARGS: the script's whole argument list instead, for the scripts that take
# other arguments; the domain must be among them). SCRIPT is relative to tests/.
#  - run through tests/integration/private_shm.sh: its own /dev/shm (as root), so that its
#    shared-memory leftover check sees its own files only; the tests run side by side (ctest -j);
#  - DOMAIN: the DDS domain(s) it uses, each test its own: a domain given twice is an error
#    (FDI_TEST_DOMAIN_OFFSET moves them all, tests/integration/lib.sh);
#  - TIMEOUT: default 240 s;
#  - SERIAL: RUN_SERIAL (nothing else runs meanwhile), for a test whose timing assertions need a
#    quiet machine (the reason is given beside each);
#  - NETNS: it makes hosts from network namespaces (root only), exit 77 = skipped;
#  - LABELS: besides `dds` (and `serial`, `netns`).
include_guard(GLOBAL)
get_filename_component(FDI_DDS_TEST_RUNNER ${CMAKE_CURRENT_LIST_DIR}/../integration/private_shm.sh ABSOLUTE)

function(fdi_add_dds_test)
  cmake_parse_arguments(T "SERIAL;NETNS" "NAME;SCRIPT;TIMEOUT" "DOMAIN;ARGS;COMMAND_ARGS;LABELS" ${ARGN})
  if(T_UNPARSED_ARGUMENTS OR NOT T_NAME OR NOT T_SCRIPT OR NOT T_DOMAIN)
    message(FATAL_ERROR "fdi_add_dds_test(NAME ... SCRIPT ... DOMAIN ...): ${ARGN}")
  endif()
  set(script ${PROJECT_SOURCE_DIR}/tests/${T_SCRIPT})
  if(NOT EXISTS ${script})
    message(FATAL_ERROR "fdi_add_dds_test(${T_NAME}): no script ${script}")
  endif()
  get_property(used GLOBAL PROPERTY FDI_DDS_DOMAINS)
  foreach(d ${T_DOMAIN})
    if(NOT d MATCHES "^[0-9]+$" OR d GREATER 232)
      message(FATAL_ERROR "fdi_add_dds_test(${T_NAME}): domain '${d}' is not in 0..232")
    endif()
    list(FIND used "${d}" at)
    if(NOT at EQUAL -1)
      get_property(owner GLOBAL PROPERTY FDI_DDS_DOMAIN_${d})
      message(FATAL_ERROR "fdi_add_dds_test(${T_NAME}): domain ${d} is already ${owner}'s")
    endif()
    set_property(GLOBAL APPEND PROPERTY FDI_DDS_DOMAINS ${d})
    set_property(GLOBAL PROPERTY FDI_DDS_DOMAIN_${d} ${T_NAME})
  endforeach()
  if(DEFINED T_COMMAND_ARGS)
    set(args ${T_COMMAND_ARGS})
  else()
    list(GET T_DOMAIN 0 domain)
    set(args ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs ${domain} ${T_ARGS})
  endif()
  add_test(NAME ${T_NAME} COMMAND bash ${FDI_DDS_TEST_RUNNER} ${script} ${args})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 240)
  endif()
  set(labels dds ${T_LABELS})
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT})
  if(T_SERIAL)
    list(APPEND labels serial)
    set_tests_properties(${T_NAME} PROPERTIES RUN_SERIAL TRUE)
  endif()
  if(T_NETNS)
    list(APPEND labels netns)
    set_tests_properties(${T_NAME} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${labels}")
endfunction()

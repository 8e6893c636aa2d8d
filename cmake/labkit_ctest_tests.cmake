# Read by ctest, not by CMake: the graded tests of one lab's test program, listed by the program
# itself when ctest starts (LABKIT_TABLE_OUT, tests/grading/table.cpp) instead of after every
# link, so that building a lab's tests runs nothing (a student's save-to-verdict wait) and the
# list is the same with Catch2 2.13 and 3.x. labkit_add_lab() writes the variables:
#   LABKIT_LAB      lab01                      LABKIT_BIN      the test program
#   LABKIT_LISTING  where the list is kept     LABKIT_CMAKE    the cmake program (for -E env)
#   LABKIT_RUN      what runs the program (CMAKE_CROSSCOMPILING_EMULATOR: qemu-aarch64 -L ...)
# Each test runs as `BIN "its name"` (Catch's test spec, `,` `[` `]` `\` escaped), labelled
# "graded;labNN", 120 s at most, headless.
if(NOT EXISTS "${LABKIT_BIN}")
  add_test("${LABKIT_LAB}: the test program" "${LABKIT_CMAKE}" -E echo
           "${LABKIT_BIN} is not built: build it first (./labkit build ${LABKIT_LAB})")
  set_tests_properties("${LABKIT_LAB}: the test program" PROPERTIES WILL_FAIL TRUE
                       LABELS "graded;${LABKIT_LAB}")
  return()
endif()
if(NOT EXISTS "${LABKIT_LISTING}" OR "${LABKIT_BIN}" IS_NEWER_THAN "${LABKIT_LISTING}")
  execute_process(COMMAND "${LABKIT_CMAKE}" -E env "LABKIT_TABLE_OUT=${LABKIT_LISTING}"
                          SDL_VIDEODRIVER=dummy ${LABKIT_RUN} "${LABKIT_BIN}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    file(REMOVE "${LABKIT_LISTING}")
    add_test("${LABKIT_LAB}: the test program" "${LABKIT_CMAKE}" -E echo
             "${LABKIT_BIN} could not list its tests (exit ${rc}): ${out}")
    set_tests_properties("${LABKIT_LAB}: the test program" PROPERTIES WILL_FAIL TRUE
                         LABELS "graded;${LABKIT_LAB}")
    return()
  endif()
endif()
file(STRINGS "${LABKIT_LISTING}" labkit_lines ENCODING UTF-8)
foreach(labkit_line IN LISTS labkit_lines)
  string(FIND "${labkit_line}" "\t" labkit_tab)
  if(labkit_tab LESS 1)
    continue()
  endif()
  string(SUBSTRING "${labkit_line}" 0 ${labkit_tab} labkit_name)
  set(labkit_spec "${labkit_name}")
  foreach(labkit_char \\ , [ ])
    string(REPLACE "${labkit_char}" "\\${labkit_char}" labkit_spec "${labkit_spec}")
  endforeach()
  add_test("${LABKIT_LAB}:${labkit_name}" ${LABKIT_RUN} "${LABKIT_BIN}" "${labkit_spec}")
  set_tests_properties("${LABKIT_LAB}:${labkit_name}" PROPERTIES TIMEOUT 120
                       ENVIRONMENT SDL_VIDEODRIVER=dummy LABELS "graded;${LABKIT_LAB}")
endforeach()

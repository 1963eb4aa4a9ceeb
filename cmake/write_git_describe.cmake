# Run at every build (not only at configure time), so that a result file names the commit its
# binary was built from. configure_file rewrites the output only when the text changes, so an
# unchanged tree recompiles nothing.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE MILLOPT_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MILLOPT_GIT_DESCRIBE)
  set(MILLOPT_GIT_DESCRIBE "unknown")
endif()
configure_file(${SOURCE_DIR}/src/git_describe.cpp.in ${OUTPUT} @ONLY)

# Runs one gmi command and checks its exit code and output (stdout + stderr).
#   cmake -DGMI=<exe> -DARGS=<;-list> -DRC=<code> -DMATCH=<regex> [-DNOMATCH=<regex>] -P run_cli.cmake
execute_process(COMMAND ${GMI} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT rc EQUAL RC)
  message(FATAL_ERROR "exit code ${rc}, expected ${RC}\n--- output ---\n${all}")
endif()
if(NOT all MATCHES "${MATCH}")
  message(FATAL_ERROR "output does not match '${MATCH}'\n--- output ---\n${all}")
endif()
if(DEFINED NOMATCH AND all MATCHES "${NOMATCH}")
  message(FATAL_ERROR "output matches '${NOMATCH}'\n--- output ---\n${all}")
endif()

# Runs an app twice on the same input and requires a bit-identical output file.
#   -DAPP=... -DARGS="a;b" -DPRM=file.prm -DOUT=prefix -DFILE=name
foreach(run 1 2)
  file(REMOVE_RECURSE "${OUT}${run}")
  execute_process(COMMAND ${APP} ${ARGS} --set "Output/Directory=${OUT}${run}" ${PRM}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${run} failed: ${rc}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}1/${FILE}" "${OUT}2/${FILE}"
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "two runs of the same input differ in ${FILE}")
endif()

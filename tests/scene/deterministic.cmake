# Runs the same small specimen twice and requires bit-identical CSV output.
foreach(run 1 2)
  file(REMOVE_RECURSE "${OUT}${run}")
  execute_process(COMMAND ${APP} --set "Specimen/Width elements=10" --set "Specimen/Height rows=20"
                          --set "Specimen/Final strain=0.01" --set "Output/Picture=false"
                          --set "Output/Directory=${OUT}${run}" ${PRM}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${run} failed: ${rc}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}1/stress_strain.csv" "${OUT}2/stress_strain.csv"
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "two runs of the same input differ")
endif()

# fsi-fluid on an unstable fixed dt (allowed by the scene) must exit 3 with a blow-up message.
execute_process(COMMAND ${PROG} ${SCENE} --out ${OUT} --set fluid.dt=2.0 --set fluid.allow_unstable_dt=true
                --set fluid.end_time=400 --set checkpoint.every=5
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "expected exit code 3, got ${rc}: ${err}")
endif()
if(NOT err MATCHES "blew up at step")
  message(FATAL_ERROR "no blow-up message: ${err}")
endif()
message(STATUS "ok: ${err}")

# Campaigns under mpirun write the same files as one process (ProcessGroup, RSTEP_WITH_MPI).
if(NOT RSTEP_WITH_MPI OR NOT MPIEXEC_EXECUTABLE OR NOT TARGET rstep)
  return()
endif()

function(rstep_mpi_test name)
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_equality.sh $<TARGET_FILE:rstep>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "mpi;cli;slow" TIMEOUT 300 RUN_SERIAL TRUE)
endfunction()

rstep_mpi_test(Mpi.EnvelopeOnTheLipmRobotIsTheSameOnThreeRanks
               experiment envelope --plant lipm --directions 3 --phases 2 --scan 2
               --resolution 0.1)
if(TARGET rstep_mujoco_experiments)
  rstep_mpi_test(Mpi.PushExperimentIsTheSameOnThreeRanks experiment push --trials 3)
  rstep_mpi_test(Mpi.EnvelopeOnTheMujocoNaoIsTheSameOnThreeRanks
                 experiment envelope --plant mujoco --directions 2 --phases 1 --resolution 0.5
                 --impulse-max 4)
endif()

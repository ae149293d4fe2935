# `rockdem run` with steel FEM platens on a small specimen: the platen fields join the .pvd series
# and the summary reports the FE ram balance.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${ROCKDEM} run --set specimen.particles=300 --set specimen.diameter_mm=8
                        --set specimen.height_mm=16 --set specimen.porosity=0.44 --set specimen.max_overlap_ratio=0.08
                        --set test.max_strain=0.001 --set platens.type=fem --set platens.thickness_mm=6
                        --set output.vtk_frames=2 --threads 2 --out ${OUT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rockdem run with FEM platens failed (${rc}): ${err}")
endif()
foreach(f vtk/platen0_00000.vtu vtk/platen1_00000.vtu summary.json)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "missing output ${f}")
  endif()
endforeach()
file(READ ${OUT}/rockdem.pvd pvd)
if(NOT pvd MATCHES "part=\"3\" file=\"vtk/platen1_00000.vtu\"")
  message(FATAL_ERROR "the .pvd does not list the platen fields")
endif()
file(READ ${OUT}/summary.json summary)
string(JSON type GET "${summary}" platens type)
string(JSON balance GET "${summary}" platens ram_balance_relative)
if(NOT type STREQUAL "fem" OR balance GREATER 1e-6)
  message(FATAL_ERROR "platens ${type}, ram balance ${balance}")
endif()

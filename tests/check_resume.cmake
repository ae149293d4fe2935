# Kills `rockdem run` part-way (after its first checkpoints), resumes it with --resume DIR, and
# checks that it finishes with the same summary numbers and the same history and crack log as an
# uninterrupted run. Whenever the kill lands (before the first checkpoint, between checkpoints, or
# after the end), once the run files exist the resumed run must agree. EFFECTS (optional) is a
# comma-separated list of key=value settings (effects.<name>.<key>=...) that the run switches on:
# their state (bond moments, crack gaps, end relief, a compliance spring) must resume too.
set(args run --set specimen.particles=300 --set specimen.diameter_mm=8 --set specimen.height_mm=16
    --set specimen.porosity=0.44 --set specimen.max_overlap_ratio=0.08 --set output.vtk_frames=4
    --set output.checkpoint_interval_steps=3000)
if(EFFECTS)
  string(REPLACE "," ";" effect_settings "${EFFECTS}")
  foreach(setting ${effect_settings})
    list(APPEND args --set ${setting})
  endforeach()
endif()
file(REMOVE_RECURSE ${OUT}/full ${OUT}/killed)
execute_process(COMMAND ${ROCKDEM} ${args} --threads 1 --out ${OUT}/full RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "uninterrupted run failed (${rc}): ${err}")
endif()
# A kill before the run has written its run files (input, overrides, packing) leaves nothing to
# resume (--resume then says "not a run directory", as it should): on a loaded machine 2.5 s can
# land there, so the kill is retried later (5, 10, 20, 40 s) until the run files exist.
foreach(delay ${KILL_AFTER_S} 5 10 20 40)
  file(REMOVE_RECURSE ${OUT}/killed)
  execute_process(COMMAND ${ROCKDEM} ${args} --threads 1 --out ${OUT}/killed TIMEOUT ${delay}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(EXISTS ${OUT}/killed/packing.csv)
    break()
  endif()
  message(STATUS "killed after ${delay} s, before the run files were written; retrying later")
endforeach()
if(EXISTS ${OUT}/killed/summary.json)
  message(STATUS "the run finished before the kill (${rc}); resuming it must still agree")
elseif(NOT EXISTS ${OUT}/killed/checkpoint.bin)
  message(STATUS "killed before the first checkpoint (${rc})")
endif()
execute_process(COMMAND ${ROCKDEM} run --resume ${OUT}/killed --threads 2 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "resumed run failed (${rc}): ${err}")
endif()
if(NOT err MATCHES "resuming from")
  message(WARNING "the resumed run did not start from a checkpoint: ${err}")
endif()
file(READ ${OUT}/full/summary.json a)
file(READ ${OUT}/killed/summary.json b)
# The resumed summary carries the packing statistics, as the uninterrupted one (not only the file
# it reloaded), and the same moduli of every definition.
foreach(path "packing;porosity" "packing;mean_coordination" "packing;max_overlap_ratio" "packing;mean_radius_mm"
             "moduli;gauge;E_average_GPa" "moduli;platen;E_tangent_50_GPa" "moduli;platen;nu_secant_50" "seating_strain")
  string(JSON va ERROR_VARIABLE ea GET "${a}" ${path})
  string(JSON vb ERROR_VARIABLE eb GET "${b}" ${path})
  if(ea OR eb OR NOT va STREQUAL vb)
    message(FATAL_ERROR "summary ${path}: uninterrupted '${va}' ${ea}, resumed '${vb}' ${eb}")
  endif()
endforeach()
foreach(key E_GPa E_secant_GPa nu peak_axial_stress_MPa strain_at_peak n_tensile_failures n_shear_failures
            n_bonds_final steps stop_reason crack_initiation_stress_MPa)
  string(JSON va GET "${a}" ${key})
  string(JSON vb GET "${b}" ${key})
  if(NOT va STREQUAL vb)
    message(FATAL_ERROR "${key}: uninterrupted ${va}, resumed ${vb}")
  endif()
endforeach()
foreach(f history.csv cracks.csv)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/full/${f} ${OUT}/killed/${f} RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "${f} differs between the uninterrupted and the resumed run")
  endif()
endforeach()
if(EXISTS ${OUT}/killed/checkpoint.bin)
  message(FATAL_ERROR "a finished run left its checkpoint behind")
endif()
if(EFFECTS)
  string(JSON n LENGTH "${b}" effects)
  if(n EQUAL 0)
    message(FATAL_ERROR "the resumed run reports no active effect; EFFECTS was ${EFFECTS}")
  endif()
endif()

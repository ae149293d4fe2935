# make-dataset and `verify --suite measured` from the command line (issue 13; the loop's decisions
# are tested in tests/test_measured_loop_run.cpp): a dataset made with an effect names nothing of
# what made it (the key goes to its own file), and the loop on a dataset without an effect writes
# its report and says "nothing_added" (one unconfined test each: this checks the programs, the
# loop's decisions on three confinements are the gtests').
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${MAKE_DATASET} --quick --pressures-MPa 0 --out ${OUT}/blind --key ${OUT}/blind_key.json
                        --effect microcracks=0.3 --set effects.bond_strength.lognormal_cv=0.2
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make-dataset failed (${rc}): ${err}")
endif()
file(GLOB files ${OUT}/blind/*)
foreach(f ${files})
  file(READ ${f} text)
  foreach(word effect crack strength lognormal fraction compliance friction moment flatness rolling)
    string(FIND "${text}" "${word}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} names what made it ('${word}')")
    endif()
  endforeach()
endforeach()
file(READ ${OUT}/blind_key.json key)
string(JSON fraction GET "${key}" effects microcracks fraction)
string(JSON cv GET "${key}" parameters effects bond_strength.lognormal_cv)
if(NOT fraction EQUAL 0.3 OR NOT cv EQUAL 0.2)
  message(FATAL_ERROR "the key lacks what made the dataset: ${key}")
endif()

execute_process(COMMAND ${MAKE_DATASET} --quick --pressures-MPa 0 --out ${OUT}/plain --key ${OUT}/plain_key.json
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make-dataset failed (${rc}): ${err}")
endif()
# A base parameter mis-set: with --set the packing stage packs another specimen (it runs the contact
# law), with --test-set the tests run on the base's packing, the loop's own (blind cases 16 and 17).
file(READ ${OUT}/plain_key.json key)
string(JSON base_packing GET "${key}" packing)
foreach(how set test-set)
  execute_process(COMMAND ${MAKE_DATASET} --quick --pressures-MPa 0 --out ${OUT}/kskn_${how} --key ${OUT}/kskn_${how}_key.json
                          --${how} contact.ks_kn=0.3 RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make-dataset --${how} failed (${rc}): ${err}")
  endif()
  file(READ ${OUT}/kskn_${how}_key.json key)
  string(JSON packing_${how} GET "${key}" packing)
  string(JSON ks_kn_${how} GET "${key}" parameters contact ks_kn)
  if(NOT ks_kn_${how} EQUAL 0.3)
    message(FATAL_ERROR "make-dataset --${how} contact.ks_kn=0.3 ran the tests at K_s/K_n ${ks_kn_${how}}")
  endif()
endforeach()
if(NOT packing_test-set STREQUAL base_packing OR packing_set STREQUAL base_packing)
  message(FATAL_ERROR "packings: base ${base_packing}, --test-set ${packing_test-set} (should be the base's), --set ${packing_set} (another)")
endif()

execute_process(COMMAND ${VERIFY} --suite measured --quick --data ${OUT}/plain --out ${OUT}/loop
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the loop failed (${rc}): ${err}")
endif()
if(NOT log MATCHES "verdict: nothing_added")
  message(FATAL_ERROR "verdict: ${log}")
endif()
if(NOT err MATCHES "\\[fit\\] run 1 \\(start\\).*ETA")
  message(FATAL_ERROR "no progress line per model run: ${err}")
endif()
foreach(f report.json report.md report.html history.jsonl)
  if(NOT EXISTS ${OUT}/loop/${f})
    message(FATAL_ERROR "the loop wrote no ${f}")
  endif()
endforeach()
# The laboratory nu (the dataset's: the model's own unconfined gauge nu) is reported beside the
# base's, and on a dataset the base made they agree to the digits printed.
file(READ ${OUT}/loop/report.md report)
if(NOT report MATCHES "Laboratory nu ([0-9.e-]+) against the unconfined test's gauge nu [^:]*: base ([0-9.e-]+)")
  message(FATAL_ERROR "report.md does not report the laboratory nu against the base's")
endif()
if(NOT CMAKE_MATCH_1 STREQUAL CMAKE_MATCH_2)
  message(FATAL_ERROR "laboratory nu ${CMAKE_MATCH_1} against the base's ${CMAKE_MATCH_2} on a dataset the base made")
endif()
# It is a term of chi2, read over the model's scatter of the gauge nu as a normal score: 0 here
# (the same run; the dataset keeps 10 digits, so at most ~1e-10).
if(NOT report MATCHES "gauge nu [0-9.e-]+: (-?[0-9.e+-]+) \\(normal score over the realizations' sd; one term of chi2")
  message(FATAL_ERROR "report.md does not score the laboratory nu as a term of chi2")
endif()
set(nu_z ${CMAKE_MATCH_1})  # (the next MATCHES resets CMAKE_MATCH_1)
if(NOT (nu_z STREQUAL "0" OR nu_z MATCHES "e-(0[6-9]|[1-9][0-9])$"))
  message(FATAL_ERROR "the laboratory nu of a dataset the base made reads ${nu_z} sd from the base's")
endif()
# The error's floor (what a right model leaves): never below the stated stress error over the peak,
# and on a dataset the base made from the same specimen the error is the digitizer's noise alone,
# not above the floor (which also counts two specimens' scatter; 1.5x for the rms's own scatter
# over one curve's ~40 points).
file(READ ${OUT}/loop/report.json json_report)
string(JSON before GET "${json_report}" error_before_rms_percent)
string(JSON floor GET "${json_report}" error_floor_before_rms_percent)
string(JSON u_stress GET "${json_report}" uncertainty stress_MPa)
string(JSON peak GET "${json_report}" base residual 0 measured_peak_MPa)
if(NOT report MATCHES "The floor, what a right model would leave")
  message(FATAL_ERROR "report.md does not state the error's floor")
endif()
# if() compares decimal numbers; math() has integers only, so awk does the two products.
execute_process(COMMAND awk "BEGIN{print ${floor} * 1.5, 100 * ${u_stress} / ${peak}}" OUTPUT_VARIABLE bounds)
string(REPLACE " " ";" bounds "${bounds}")
list(GET bounds 0 floor_x1_5)
list(GET bounds 1 stated_floor)
string(STRIP "${stated_floor}" stated_floor)
if(NOT floor GREATER_EQUAL stated_floor OR before GREATER floor_x1_5)
  message(FATAL_ERROR "the error's floor ${floor}% (stated stress error alone ${stated_floor}%) against the error ${before}%")
endif()
# A second start on the same --out without --resume is refused (the history is never overwritten).
execute_process(COMMAND ${VERIFY} --suite measured --quick --data ${OUT}/plain --out ${OUT}/loop
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "exists; continue it with --resume")
  message(FATAL_ERROR "a second start was not refused (${rc}): ${err}")
endif()

# bench_rti's instruction table (bench_instructions.hpp) from an instructions JSON written
# here, in instructions.py's form:
#   cmake -DBENCH=bench_rti -DWORK=DIR -DCASE=table|missing -P bench_instructions_check.cmake
# table: the timed solver's rows are printed with these numbers (a null count as "-")
# and copied into bench_rti's JSON, a solver it does not time is neither;
# missing: no file, and a file without the timed solver, each say so in one line, and
# bench_rti still exits 0 with the solver under "missing".
file(MAKE_DIRECTORY "${WORK}")
set(counts "${WORK}/instructions_${CASE}.json")
set(out "${WORK}/bench_rti_${CASE}.json")

function(run_bench file)
  execute_process(COMMAND "${BENCH}" "${out}" --only pendulum_swingup --samples 20 --instructions "${file}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "bench_rti exited ${rc}:\n${text}${err}")
  endif()
  file(READ "${out}" json)
  set(text "${text}" PARENT_SCOPE)
  set(json "${json}" PARENT_SCOPE)
endfunction()

function(expect what regex)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "no ${what} (/${regex}/) in bench_rti's output:\n${text}")
  endif()
endfunction()

function(expect_json value)
  string(JSON got GET "${json}" instructions ${ARGN})
  if(NOT got STREQUAL "${value}")
    message(FATAL_ERROR "bench_rti's JSON: instructions ${ARGN} is '${got}', not '${value}'")
  endif()
endfunction()

if(CASE STREQUAL "table")
  file(WRITE "${counts}" [=[{"samples": [2, 11], "instructions": [
  {"solver": "vehicle_nmpc", "call": "prepare", "x86_O2": 4380001, "x86_O3": 3760001, "O2_over_O3": 1.16,
   "cortex_m7": 4850001, "cortex_m4f_single": 5620001},
  {"solver": "pendulum_swingup", "call": "prepare", "x86_O2": 612345, "x86_O3": 498765, "O2_over_O3": 1.23,
   "cortex_m7": 734567, "cortex_m4f_single": 845679},
  {"solver": "pendulum_swingup", "call": "feedback", "x86_O2": 310123, "x86_O3": 275321, "O2_over_O3": 1.13,
   "cortex_m7": 312777, "cortex_m4f_single": null}]}]=])
  run_bench("${counts}")
  expect("header" "solver +call +x86 -O2 +x86 -O3 +O2/O3 +Cortex-M7 [(]QEMU[)] +M4F single [(]QEMU[)]")
  expect("prepare row" "\npendulum_swingup +prepare +612345 +498765 +1.23 +734567 +845679\n")
  expect("feedback row" "\npendulum_swingup +feedback +310123 +275321 +1.13 +312777 +-\n")
  if(text MATCHES "vehicle_nmpc|instruction counts:")
    message(FATAL_ERROR "an untimed solver's row or a missing-counts line:\n${text}")
  endif()
  string(JSON n LENGTH "${json}" instructions rows)
  if(NOT n EQUAL 2)
    message(FATAL_ERROR "bench_rti's JSON has ${n} instruction rows, not 2")
  endif()
  expect_json(612345 rows 0 x86_O2)
  expect_json(845679 rows 0 cortex_m4f_single)
  expect_json(feedback rows 1 call)
  expect_json(312777 rows 1 cortex_m7)
  expect_json("[]" missing)
elseif(CASE STREQUAL "missing")
  file(REMOVE "${counts}")
  run_bench("${counts}")
  expect("missing-file line" "\ninstruction counts: no [^\n]*instructions_missing.json; make it with `ctest -R bench[.]instructions_x86_arm`")
  expect_json(pendulum_swingup missing 0)
  expect_json("[]" rows)
  file(WRITE "${counts}" [=[{"instructions": [{"solver": "crane_nmpc", "call": "prepare", "x86_O2": 1,
    "x86_O3": 1, "O2_over_O3": 1.0, "cortex_m7": 1, "cortex_m4f_single": 1}]}]=])
  run_bench("${counts}")
  expect("missing-solver line" "\ninstruction counts: none for pendulum_swingup in [^\n]*[(]instructions.py measures tests/embedded's loops: crane_nmpc[)]\n")
  expect_json(pendulum_swingup missing 0)
else()
  message(FATAL_ERROR "CASE is table or missing, not '${CASE}'")
endif()

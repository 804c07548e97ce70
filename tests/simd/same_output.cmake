# SPDX-License-Identifier: MIT
# Runs programs A and B (under EMU, the cross build's emulator, where given,
# its words separated by spaces) and fails unless both succeed and print the same.
separate_arguments(emu UNIX_COMMAND "${EMU}")
execute_process(COMMAND ${emu} ${A} OUTPUT_VARIABLE out_a RESULT_VARIABLE rc_a)
execute_process(COMMAND ${emu} ${B} OUTPUT_VARIABLE out_b RESULT_VARIABLE rc_b)
if(NOT rc_a EQUAL 0 OR NOT rc_b EQUAL 0)
  message(FATAL_ERROR "exit codes ${rc_a} and ${rc_b}")
endif()
if(NOT out_a STREQUAL out_b)
  message(FATAL_ERROR "the library and its scalar-only build differ:\n${out_a}\nagainst\n${out_b}")
endif()
message(STATUS "the same:\n${out_a}")

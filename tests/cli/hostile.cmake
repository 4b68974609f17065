# Hostile input through the real executable, one CTest test per case of tests/cli/hostile.sh.
if(TARGET gmi)
  foreach(case dev_full dev_null read_devices folder_is_not_empty_file output_is_input
               no_empty_folder_left unknown_command synth_heading synth_margin
               synth_extrapolated_length weights_frame build_p_hint quiet_is_quiet info_json_utf8
               nul_in_message frame_time convert_fps align_max_run manifest_max_run)
    add_test(NAME cli.hostile.${case}
             COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/hostile.sh $<TARGET_FILE:gmi>
                     ${PROJECT_SOURCE_DIR}/tests/data ${CMAKE_CURRENT_BINARY_DIR}/hostile/${case} ${case})
    set_tests_properties(cli.hostile.${case} PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "PASS ${case}"
                         FAIL_REGULAR_EXPRESSION "FAIL ${case}")
  endforeach()
endif()

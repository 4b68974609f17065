# CLI tests through CTest: the built gmi executable, its output and exit codes
# (0 success, 1 bad input with one line on stderr, 2 usage error).
set(GMI_MOCAP ${PROJECT_SOURCE_DIR}/../shared/data/mocap)
set(GMI_BVH_FIXTURES ${PROJECT_SOURCE_DIR}/tests/data/bvh)
set(GMI_CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${GMI_CLI_OUT})

# gmi_cli_test: cmake/GmiModule.cmake.

set(bandai ${GMI_MOCAP}/bandai-namco-research-motiondataset/dataset-2_walk_normal_001.bvh)
set(cmu ${GMI_MOCAP}/cmu-via-bvh11/131_01.bvh)

gmi_cli_test(NAME cli.help ARGS --help RC 0 STDOUT_RE "info^^convert")
gmi_cli_test(NAME cli.info.help ARGS info^^--help RC 0
             STDOUT_RE "Example:^^gmi info [^\n]*131_01.bvh^^--json")
gmi_cli_test(NAME cli.convert.help ARGS convert^^--help RC 0
             STDOUT_RE "Example:^^gmi convert [^\n]*--rotation-order ZXY --fps 30 --frames 100:400^^slerp")

gmi_cli_test(NAME cli.info.text ARGS info^^${bandai} RC 0
             STDOUT_RE "joints: +22 [(][+] 5 end sites[)], 132 channels^^frames: +273 at 30 fps^^duration 9.1 s^^root travel: joint Hips^^\n +joint_Root +.Xposition Yposition Zposition Zrotation Xrotation Yrotation.\n +Hips ")
gmi_cli_test(NAME cli.info.json ARGS info^^${cmu}^^--json RC 0
             STDOUT_RE "\"frames\": 994,^^\"joint_count\": 31,^^\"channel_count\": 96,^^\"bounding_box\"^^\"root_travel\"^^\"name\": \"LeftShoulder\"")

# Bad input: exit 1, one line on stderr naming file, line and what was expected; nothing on stdout.
gmi_cli_test(NAME cli.info.bad_file ARGS info^^${GMI_BVH_FIXTURES}/err_too_few_numbers.bvh RC 1
             STDERR_RE "^gmi: error: [^\n]*err_too_few_numbers.bvh:20: frame 1 has 8 numbers[;] expected 9 [(]one per channel[)]\n$"
             STDERR_ONE_LINE STDOUT_EMPTY)
gmi_cli_test(NAME cli.info.missing_file ARGS info^^${GMI_CLI_OUT}/does-not-exist.bvh RC 1
             STDERR_RE "^gmi: error: [^\n]*does-not-exist.bvh: cannot open for reading" STDERR_ONE_LINE STDOUT_EMPTY)

# Usage errors: exit 2, one line.
gmi_cli_test(NAME cli.usage.no_file ARGS info RC 2 STDERR_RE "^gmi: [^\n]*file" STDERR_ONE_LINE)
gmi_cli_test(NAME cli.usage.unknown_command ARGS frobnicate RC 2 STDERR_RE "^gmi: " STDERR_ONE_LINE)
gmi_cli_test(NAME cli.usage.bad_rotation_order ARGS convert^^${cmu}^^${GMI_CLI_OUT}/never.bvh^^--rotation-order^^QQQ RC 2
             STDERR_RE "^gmi: [^\n]*rotation-order" STDERR_ONE_LINE ABSENT ${GMI_CLI_OUT}/never.bvh)
gmi_cli_test(NAME cli.usage.bad_frames ARGS convert^^${cmu}^^${GMI_CLI_OUT}/never.bvh^^--frames^^abc RC 2
             STDERR_RE "^gmi: [^\n]*--frames[^\n]*A:B" STDERR_ONE_LINE ABSENT ${GMI_CLI_OUT}/never.bvh)
gmi_cli_test(NAME cli.usage.bad_fps ARGS convert^^${cmu}^^${GMI_CLI_OUT}/never.bvh^^--fps^^0 RC 2
             STDERR_RE "^gmi: [^\n]*positive number of frames per second" STDERR_ONE_LINE ABSENT ${GMI_CLI_OUT}/never.bvh)

# convert, then read the result back.
gmi_cli_test(NAME cli.convert.run
             ARGS convert^^${cmu}^^${GMI_CLI_OUT}/converted.bvh^^--rotation-order^^ZXY^^--fps^^30^^--frames^^100:400 RC 0
             STDOUT_RE "wrote [^\n]*converted.bvh: 76 frames at 30 fps"
             PROPERTIES FIXTURES_SETUP cli_converted)
gmi_cli_test(NAME cli.convert.check ARGS info^^${GMI_CLI_OUT}/converted.bvh^^--json RC 0
             STDOUT_RE "\"frames\": 76,^^\"frame_time\": 0.0333333[0-9]*,^^\"name\": \"LeftShoulder\",[ \n]*\"parent\": \"LeftCollar\",[^}]*\"Zrotation\",[ \n]*\"Xrotation\",[ \n]*\"Yrotation\"^^\"name\": \"LeftHip\",[^}]*\"Zrotation\",[ \n]*\"Xrotation\",[ \n]*\"Yrotation\""
             PROPERTIES FIXTURES_REQUIRED cli_converted)
gmi_cli_test(NAME cli.convert.bad_range ARGS convert^^${cmu}^^${GMI_CLI_OUT}/never.bvh^^--frames^^500:2000 RC 1
             STDERR_RE "^gmi: error: [^\n]*131_01.bvh: --frames 500:2000 selects .500, 2000[)] but the file has 994 frames"
             STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${GMI_CLI_OUT}/never.bvh)
gmi_cli_test(NAME cli.convert.bad_input_writes_nothing ARGS convert^^${GMI_BVH_FIXTURES}/err_nan.bvh^^${GMI_CLI_OUT}/never.bvh RC 1
             STDERR_RE "^gmi: error: [^\n]*err_nan.bvh:19: found 'nan'" STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${GMI_CLI_OUT}/never.bvh)
include(${CMAKE_CURRENT_SOURCE_DIR}/hostile.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/units_and_messages.cmake)

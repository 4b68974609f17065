gmi_test(NAME gmi_align_tests
  SOURCES root_test.cpp facing_test.cpp pose_distance_test.cpp dtw_test.cpp contacts_test.cpp
          align_test.cpp foot_lock_test.cpp hostile_test.cpp
  DEPS gmi::align
  LABELS align)

# The align commands through CTest (gmi_cli_test, cmake/GmiModule.cmake: exit code and output
# regexes; lists separated by "^^").
set(align_mocap ${PROJECT_SOURCE_DIR}/../shared/data/mocap)
set(align_walk13 ${align_mocap}/bandai-namco-research-motiondataset/dataset-2_walk_normal_013.bvh)
set(align_walk07 ${align_mocap}/bandai-namco-research-motiondataset/dataset-2_walk_normal_007.bvh)
set(align_cmu ${align_mocap}/cmu-via-assimp/01_01.bvh)
set(align_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
file(MAKE_DIRECTORY ${align_out})

gmi_cli_test(NAME cli.align.help LABELS align ARGS align^^--help RC 0
                   STDOUT_RE "Example:^^gmi align ref.bvh walk.bvh -o [^\n]*--path path.csv")
gmi_cli_test(NAME cli.contacts.help LABELS align ARGS contacts^^--help RC 0
                   STDOUT_RE "Example:^^gmi contacts walk.bvh --csv")
gmi_cli_test(NAME cli.segment.help LABELS align ARGS segment^^--help RC 0
                   STDOUT_RE "Example:^^gmi segment walk.bvh --foot left --strides 2 -o")
gmi_cli_test(NAME cli.align.text LABELS align
                   ARGS align^^${align_walk13}^^${align_walk07}^^-o^^${align_out}/aligned.bvh^^--path^^${align_out}/path.csv^^--contact-keyframes
                   RC 0
                   STDOUT_RE "length ratio +1.0[0-9]+^^slope A'.t. +min [0-9.]+ +max [0-9.]+^^pose distance mean per frame: before [0-9.]+ .RMS [0-9.]+., after [0-9.]+^^wrote [^\n]*aligned.bvh .210 frames.")
gmi_cli_test(NAME cli.contacts.csv LABELS align ARGS contacts^^${align_walk13}^^--csv RC 0
                   STDOUT_RE "^foot,start,end,frames\nFoot_L,0,7,7\nFoot_L,25,40,15\n^^Foot_R,9,23,14\n")
gmi_cli_test(NAME cli.segment.window LABELS align
                   ARGS segment^^${align_walk13}^^--foot^^left^^--strides^^2^^-o^^${align_out}/seg.bvh
                   RC 0 STDOUT_RE "window \\[25, 92\\] \\(68 frames, 2 strides of Foot_L\\)^^wrote [^\n]*seg.bvh")
gmi_cli_test(NAME cli.segment.no_contact LABELS align ARGS segment^^${align_walk13}^^--foot-joint^^Head RC 1
                   STDERR_ONE_LINE
                   STDERR_RE "no contact found for foot 'Head' .height within 8 units[^\n]*below 30 units/s")
gmi_cli_test(NAME cli.align.different_skeletons LABELS align ARGS align^^${align_walk13}^^${align_cmu} RC 1
                   STDERR_ONE_LINE
                   STDERR_RE "01_01.bvh: skeleton differs from the reference [^\n]*joint 0: 'joint_Root' vs 'Hips'")
gmi_cli_test(NAME cli.segment.bad_frames LABELS align ARGS segment^^${align_walk13}^^--frames^^50:20 RC 1
                   STDERR_ONE_LINE STDERR_RE "--frames 50:20")

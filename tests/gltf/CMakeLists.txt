# gmi::gltf (docs/gltf.md): round trips on every shared clip, the reader's rules, bad files.
gmi_test(NAME gmi_gltf_tests SOURCES gltf_test.cpp model_test.cpp DEPS gmi::gltf gmi::interp nlohmann_json::nlohmann_json
         LABELS gltf)
# Real clients on the files gmi writes: Khronos' glTF-Validator and three.js' GLTFLoader in node
# (npm packages of web/package.json, installed by web/CMakeLists.txt's npm ci). The Release tree
# only: the sanitizer tree installs no npm packages (web/CMakeLists.txt), and the clients test the
# files, not gmi's memory.
if(NOT GMI_SANITIZE)
  find_program(GMI_NODE_FOR_TESTS node REQUIRED)
  gmi_test(NAME gmi_gltf_client_tests SOURCES client_test.cpp
           DEPS gmi::gltf gmi::interp gmi::gen gmi::chain nlohmann_json::nlohmann_json LABELS gltf CLIENT)
  target_compile_definitions(gmi_gltf_client_tests PRIVATE
    GMI_NODE="${GMI_NODE_FOR_TESTS}"
    GMI_GLTF_CHECK="${PROJECT_BINARY_DIR}/web/node/tests/gltf_check.mjs")
  add_dependencies(gmi_gltf_client_tests gmi_web)
endif()

# The commands: convert both ways, info, synth to .glb; what they write validated by Khronos'
# validator (0 errors, 0 warnings); bad files refused with one line.
if(TARGET gmi)
  set(_g ${CMAKE_CURRENT_BINARY_DIR}/cli_gltf)
  set(_bandai ${PROJECT_SOURCE_DIR}/../shared/data/mocap/bandai-namco-research-motiondataset/dataset-2_walk_normal_001.bvh)
  gmi_cli_test(NAME cli.gltf.convert_to_glb ARGS convert ${_bandai} ${_g}/walk.glb --scale 0.01
               CLEAN ${_g} STDOUT_RE "wrote [^\n]*walk.glb: 273 frames at 30 fps" EXISTS ${_g}/walk.glb
               LABELS gltf PROPERTIES FIXTURES_SETUP cli_gltf_walk)
  gmi_cli_test(NAME cli.gltf.convert_to_gltf ARGS convert ${_bandai} ${_g}/walk.gltf --scale 0.01 --frames 0:40
               STDOUT_RE "wrote [^\n]*walk.gltf: 40 frames" EXISTS ${_g}/walk.gltf
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_gltf_walk FIXTURES_SETUP cli_gltf_files)
  gmi_cli_test(NAME cli.gltf.convert_back ARGS convert ${_g}/walk.glb ${_g}/back.bvh --scale 100
               STDOUT_RE "wrote [^\n]*back.bvh: 273 frames at 30 fps" EXISTS ${_g}/back.bvh
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_gltf_walk FIXTURES_SETUP cli_gltf_files)
  gmi_cli_test(NAME cli.gltf.convert_glb_to_glb ARGS convert ${_g}/walk.glb ${_g}/walk30.glb --fps 15
               STDOUT_RE "wrote [^\n]*walk30.glb: 137 frames at 15 fps" EXISTS ${_g}/walk30.glb
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_gltf_walk FIXTURES_SETUP cli_gltf_files)
  gmi_cli_test(NAME cli.gltf.info ARGS info ${_g}/walk.glb
               STDOUT_RE "glTF 2.0, written by gmi^^1 skins^^animation 0: 'gmi', 44 channels, up to 273 keys^^22 joints, 273 frames at 30 fps^^  joint_Root\n    Hips"
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_gltf_walk)
  gmi_cli_test(NAME cli.gltf.info_json ARGS info ${_g}/walk.glb --json
               STDOUT_RE "\"format\": \"glTF 2.0\"^^\"frames\": 273"
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_gltf_walk)
  gmi_cli_test(NAME cli.gltf.synth ARGS synth ${PROJECT_BINARY_DIR}/tests/interp/cli_interp/m.gmi
                    --at 100,80 --scale 0.01 -o ${_g}_synth/synth.glb
               CLEAN ${_g}_synth STDOUT_RE "wrote [^\n]*synth.glb" EXISTS ${_g}_synth/synth.glb
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_interp_model FIXTURES_SETUP cli_gltf_synth)
  gmi_cli_test(NAME cli.gltf.animation_on_bvh ARGS convert ${_bandai} ${_g}/never.bvh --animation 1
               RC 1 STDERR_ONE_LINE STDERR_RE "--animation: applies to a .glb or .gltf input"
               ABSENT ${_g}/never.bvh LABELS gltf)
  gmi_cli_test(NAME cli.gltf.truncated ARGS info ${PROJECT_SOURCE_DIR}/tests/data/gltf/bad/truncated.glb
               RC 1 STDERR_ONE_LINE STDERR_RE "truncated.glb: GLB header says [0-9]+ bytes, the file has [0-9]+"
               LABELS gltf)
  gmi_cli_test(NAME cli.gltf.outside_folder ARGS convert ${PROJECT_SOURCE_DIR}/tests/data/gltf/bad/outside.gltf ${_g}/never2.bvh
               RC 1 STDERR_ONE_LINE STDERR_RE "outside.gltf: buffer uri names '[^']*', outside the glTF file's folder"
               ABSENT ${_g}/never2.bvh LABELS gltf)
  # gmi character: the generated body of a BVH model, Blender's mesh of a model built from its
  # skinned fixture (tests/data/gltf/skinned_model.toml, cm), and a refusal.
  set(_c ${CMAKE_CURRENT_BINARY_DIR}/cli_character)
  gmi_cli_test(NAME cli.gltf.character ARGS character ${PROJECT_BINARY_DIR}/tests/interp/cli_interp/m.gmi
                    -o ${_c}/body.glb --scale 0.01
               CLEAN ${_c} STDOUT_RE "wrote [^\n]*body.glb: the generated body, 22 joints, rest pose, 0.01 metres per model unit"
               EXISTS ${_c}/body.glb
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_interp_model FIXTURES_SETUP cli_gltf_character)
  gmi_cli_test(NAME cli.gltf.character_model ARGS build ${PROJECT_SOURCE_DIR}/tests/data/gltf/skinned_model.toml
                    -q -o ${_c}_skinned/skinned.gmi
               CLEAN ${_c}_skinned EXISTS ${_c}_skinned/skinned.gmi
               LABELS gltf PROPERTIES FIXTURES_SETUP cli_gltf_skinned_model)
  gmi_cli_test(NAME cli.gltf.character_skinned ARGS character ${_c}_skinned/skinned.gmi -o ${_c}_skinned/skinned.gltf
               STDOUT_RE "wrote [^\n]*skinned.gltf: the samples' skinned mesh, 4 joints, rest pose, 0.01 metres per model unit"
               EXISTS ${_c}_skinned/skinned.gltf
               LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_gltf_skinned_model FIXTURES_SETUP cli_gltf_character)
  gmi_cli_test(NAME cli.gltf.character_not_gltf ARGS character ${PROJECT_BINARY_DIR}/tests/interp/cli_interp/m.gmi
                    -o ${_c}_never/body.bvh
               RC 1 STDERR_ONE_LINE STDERR_RE "--output: '[^']*body.bvh' is not a .glb or .gltf file"
               ABSENT ${_c}_never/body.bvh LABELS gltf PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  if(NOT GMI_SANITIZE)
    add_test(NAME cli.gltf.validator
             COMMAND ${GMI_NODE_FOR_TESTS} ${PROJECT_BINARY_DIR}/web/node/tests/gltf_check.mjs validate
                     ${_g}/walk.glb ${_g}/walk.gltf ${_g}/walk30.glb ${_g}_synth/synth.glb
                     ${_c}/body.glb ${_c}_skinned/skinned.gltf)
    set_tests_properties(cli.gltf.validator PROPERTIES LABELS "cli;gltf"
                         FIXTURES_REQUIRED "cli_gltf_walk;cli_gltf_files;cli_gltf_synth;cli_gltf_character")
  endif()
endif()

# gmi::gltf (docs/gltf.md): round trips on every shared clip, the reader's rules, bad files.
gmi_test(NAME gmi_gltf_tests SOURCES gltf_test.cpp DEPS gmi::gltf nlohmann_json::nlohmann_json
         LABELS gltf)
# Real clients on the files gmi writes: Khronos' glTF-Validator and three.js' GLTFLoader in node
# (npm packages of web/package.json, installed by web/CMakeLists.txt's npm ci). The Release tree
# only: the sanitizer tree installs no npm packages (web/CMakeLists.txt), and the clients test the
# files, not gmi's memory.
if(NOT GMI_SANITIZE)
  find_program(GMI_NODE_FOR_TESTS node REQUIRED)
  gmi_test(NAME gmi_gltf_client_tests SOURCES client_test.cpp
           DEPS gmi::gltf gmi::interp gmi::gen nlohmann_json::nlohmann_json LABELS gltf)
  target_compile_definitions(gmi_gltf_client_tests PRIVATE
    GMI_NODE="${GMI_NODE_FOR_TESTS}"
    GMI_GLTF_CHECK="${PROJECT_BINARY_DIR}/web/node/tests/gltf_check.mjs")
  add_dependencies(gmi_gltf_client_tests gmi_web)
endif()

# gmi::gltf: glTF 2.0 in and out (docs/gltf.md) on Debian's tinygltf, whose implementation is
# compiled here (tinygltf_impl.cpp, images off) with Debian's nlohmann-json: offline only, the
# runtime does not link it (src/CMakeLists.txt checks its link closure).
find_path(GMI_TINYGLTF_INCLUDE tiny_gltf.h REQUIRED)
gmi_module(NAME gltf SOURCES gltf.cpp write.cpp motion_file.cpp tinygltf_impl.cpp
           DEPS gmi::motion gmi::align nlohmann_json::nlohmann_json)
target_include_directories(gmi_gltf SYSTEM PRIVATE ${GMI_TINYGLTF_INCLUDE})
set_source_files_properties(tinygltf_impl.cpp TARGET_DIRECTORY gmi_gltf
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

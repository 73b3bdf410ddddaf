# libFuzzer targets, one per mesh format (same source, different file extension), built only
# with -DSIGHTLINE_FUZZ=ON and clang. The whole project is then compiled with
# -fsanitize=fuzzer-no-link,address,undefined (see the top-level CMakeLists.txt) so the
# fuzzer sees coverage in our code, not just in this file. Run them with scripts/fuzz.sh.
# Text formats (stl obj ply off, seeds in tests/fuzz_corpus/) and the binary / container formats
# CAD exports use (glTF, GLB, FBX, 3MF, COLLADA; seeds from assimp-testmodels, see fuzz.sh).
foreach(fmt stl obj ply off gltf glb fbx 3mf dae)
  add_executable(fuzz_mesh_${fmt} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_mesh_${fmt} PRIVATE SIGHTLINE_FUZZ_EXT=".${fmt}")
  target_link_libraries(fuzz_mesh_${fmt} PRIVATE sightline_core sightline_io)
  target_link_options(fuzz_mesh_${fmt} PRIVATE -fsanitize=fuzzer)
  sightline_target_warnings(fuzz_mesh_${fmt})
endforeach()

# libFuzzer targets, one per mesh format (same source, different file extension), built only
# with -DSIGHTLINE_FUZZ=ON and clang. The whole project is then compiled with
# -fsanitize=fuzzer-no-link,address,undefined (see the top-level CMakeLists.txt) so the
# fuzzer sees coverage in our code, not just in this file. Run them with scripts/fuzz.sh.
# Text formats (stl obj ply off, seeds in tests/fuzz_corpus/) and the binary / container formats
# CAD exports use (glTF, GLB, FBX, 3MF, COLLADA; seeds from assimp-testmodels, see fuzz.sh).
# fuzz_mesh_3mfmodel: the 3MF model part (XML) alone, wrapped in an intact package by the target.
foreach(fmt stl obj ply off gltf glb fbx 3mf dae 3mfmodel)
  set(ext ${fmt})
  add_executable(fuzz_mesh_${fmt} fuzz_mesh.cpp)
  if(fmt STREQUAL "3mfmodel")
    set(ext 3mf)
    target_compile_definitions(fuzz_mesh_${fmt} PRIVATE SIGHTLINE_FUZZ_3MF_MODEL)
  endif()
  target_compile_definitions(fuzz_mesh_${fmt} PRIVATE SIGHTLINE_FUZZ_EXT=".${ext}")
  target_link_libraries(fuzz_mesh_${fmt} PRIVATE sightline_core sightline_io)
  target_link_options(fuzz_mesh_${fmt} PRIVATE -fsanitize=fuzzer)
  sightline_target_warnings(fuzz_mesh_${fmt})
endforeach()

# Sightline's own input files (fuzz/input_readers.hpp): plan.json as export, audit and render
# read it, viewpoint CSVs, camera TOML, batch manifests; seeds in tests/fuzz_corpus/KIND.
foreach(kind plan_json viewpoints camera manifest)
  add_executable(fuzz_${kind} fuzz_input.cpp)
  target_compile_definitions(fuzz_${kind} PRIVATE SIGHTLINE_FUZZ_KIND="${kind}")
  target_link_libraries(fuzz_${kind} PRIVATE sightline_core sightline_io)
  target_link_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer)
  sightline_target_warnings(fuzz_${kind})
endforeach()

# Seeds for the 3MF targets (scripts/fuzz.sh): assimp-testmodels has a single .3mf file, so
# small models of other formats are exported to 3MF with assimp's exporter.
add_executable(fuzz_seeds_3mf seeds_3mf.cpp)
target_link_libraries(fuzz_seeds_3mf PRIVATE assimp::assimp PkgConfig::MINIZIP)
sightline_target_warnings(fuzz_seeds_3mf)

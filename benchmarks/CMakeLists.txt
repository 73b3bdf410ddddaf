# Benchmarks are driven by scripts in this folder through the `sightline bench` commands;
# generators for large meshes live here. A bench named bench_render* also links the renderer.
file(GLOB SIGHTLINE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${SIGHTLINE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sightline_core sightline_io)
  if(name MATCHES "^bench_render")
    target_link_libraries(${name} PRIVATE sightline_render)
  endif()
  sightline_target_warnings(${name})
endforeach()

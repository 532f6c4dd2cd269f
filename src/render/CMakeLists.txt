# The only code with OSMesa / GL: off-screen renderer, camera, frame sinks (PNG, ffmpeg pipe).
# libOSMesa is not linked: gl_context.cpp loads it (and the libLLVM under it) with dlopen at the
# first context, so a run that never renders starts without them; only its headers are used here.
add_library(tocsim_render scene.cpp camera.cpp mesh.cpp hud.cpp gl_context.cpp renderer.cpp
            frame_sink.cpp frame_player.cpp video_recorder.cpp leader_path.cpp)
target_link_libraries(tocsim_render PUBLIC tocsim_model PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(tocsim_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS})

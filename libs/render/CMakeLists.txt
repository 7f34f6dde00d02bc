# The VR view's domain (docs/VR_CONSOLE.md): the scene from the geometry file, viewpoints, stereo with
# asymmetric frustums, lens pre-warp, the HUD, the frame code, JPEG; headless GL through EGL. No DDS.
vdt_add_library(vdt_render
  SOURCES
    src/scene_state.cpp
    src/mesh.cpp
    src/vehicle_model.cpp
    src/world_model.cpp
    src/camera.cpp
    src/frame_code.cpp
    src/jpeg_encoder.cpp
    src/lens_warp.cpp
    src/hud.cpp
    src/gl_context.cpp
    src/scene_renderer.cpp
    src/frame_pipeline.cpp
    src/overlapped_pipeline.cpp
  DEPS vdt::geometry Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE_DEPS PkgConfig::EGL PkgConfig::GLESV2 PkgConfig::TURBOJPEG)
target_include_directories(vdt_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# render: the OpenGL 4.5 renderer (headless through EGL, or in the viewer's context) and the CPU
# reference renderer with the same equations. No Qt.
add_library(bauvox_render STATIC
    src/EglContext.cpp
    src/FrameSetup.cpp
    src/Gradient.cpp
    src/GlRenderer.cpp
    src/PassPrograms.cpp
    src/RaycastPass.cpp
    src/RaycastProgram.cpp
    src/RayStatistics.cpp
    src/ReferenceRenderer.cpp
    src/ShaderInterface.cpp
    src/ShaderLibrary.cpp
    src/VolumeTextureCache.cpp
    src/gl/ProgramBuilder.cpp
)
add_library(bauvox::render ALIAS bauvox_render)
target_include_directories(bauvox_render PUBLIC include PRIVATE src)
target_link_libraries(bauvox_render
    PUBLIC bauvox::core glm::glm
    PRIVATE OpenGL::OpenGL OpenGL::EGL Threads::Threads bauvox_warnings)

set(BAUVOX_SHADER_FILES
    fullscreen.vert
    mesh.frag
    mesh.vert
    modes/along_ray.glsl
    modes/boundary.glsl
    modes/cloud.glsl
    modes/contours.glsl
    modes/cross_section.glsl
    raycast.frag
    raycast/frame.glsl
    raycast/layers.glsl
    raycast/masks.glsl
    raycast/operators.glsl
    raycast/shading.glsl
)
bauvox_embed_shaders(TARGET bauvox_render ROOT "${PROJECT_SOURCE_DIR}/shaders" FILES ${BAUVOX_SHADER_FILES})
if(BAUVOX_SHADERS_FROM_DISK)
    target_compile_definitions(bauvox_render PRIVATE BAUVOX_SHADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/shaders")
endif()

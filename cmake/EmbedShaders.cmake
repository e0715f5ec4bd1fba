# bauvox_embed_shaders(TARGET <target> ROOT <dir> FILES <relative paths...>)
#
# Generates a C++ source that holds every listed shader file as a string, keyed by its path
# relative to ROOT, and adds it to TARGET. The generator runs at build time, so editing a shader
# re-embeds it without re-running CMake. The generated file defines
# bauvox::render::embeddedShaderSources() (declared in render/src/EmbeddedShaders.hpp).
set(BAUVOX_EMBED_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/EmbedShadersScript.cmake")

function(bauvox_embed_shaders)
    cmake_parse_arguments(ARG "" "TARGET;ROOT" "FILES" ${ARGN})
    set(output "${CMAKE_CURRENT_BINARY_DIR}/EmbeddedShaders.cpp")
    set(inputs "")
    foreach(file IN LISTS ARG_FILES)
        list(APPEND inputs "${ARG_ROOT}/${file}")
    endforeach()
    string(REPLACE ";" "|" file_arg "${ARG_FILES}")
    add_custom_command(
        OUTPUT "${output}"
        COMMAND ${CMAKE_COMMAND} "-DROOT=${ARG_ROOT}" "-DFILES=${file_arg}" "-DOUTPUT=${output}"
                -P "${BAUVOX_EMBED_SCRIPT}"
        DEPENDS ${inputs} "${BAUVOX_EMBED_SCRIPT}"
        COMMENT "Embedding shaders into ${ARG_TARGET}"
        VERBATIM)
    target_sources(${ARG_TARGET} PRIVATE "${output}")
endfunction()

# core: the data model (volume, mesh, transfer function, scene + JSON, images). No Qt, no GL.
add_library(bauvox_core STATIC
    src/Animation.cpp
    src/AtomicFile.cpp
    src/BrickedVolume.cpp
    src/Camera.cpp
    src/DelimitedText.cpp
    src/DerivedLayers.cpp
    src/Error.cpp
    src/Expression.cpp
    src/Histogram.cpp
    src/Image.cpp
    src/JsonNode.cpp
    src/LayerRegistration.cpp
    src/LayerResolution.cpp
    src/MessageText.cpp
    src/Mesh.cpp
    src/MeshBuilder.cpp
    src/PointCloud.cpp
    src/RenderMode.cpp
    src/RgbaOperator.cpp
    src/ScalarType.cpp
    src/Scene.cpp
    src/SceneJson.cpp
    src/SizeLimits.cpp
    src/TextFile.cpp
    src/TimeLine.cpp
    src/TransferFunction.cpp
    src/Volume.cpp
)
add_library(bauvox::core ALIAS bauvox_core)
target_include_directories(bauvox_core PUBLIC include)
# GLM is header-only vector math used by the core types' geometry (dvec3, dmat4). nlohmann-json is
# public because JsonNode (the strict JSON reader shared by scenes, surveys and control points)
# names its type.
target_link_libraries(bauvox_core
    PUBLIC glm::glm nlohmann_json::nlohmann_json
    PRIVATE PNG::PNG bauvox_warnings)

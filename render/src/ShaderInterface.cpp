#include "ShaderInterface.hpp"

#include <utility>

#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Expression.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox::render::shader {

std::string_view reductionMacro(AlongRayReduction reduction) noexcept {
    switch (reduction) {
        case AlongRayReduction::None: return "REDUCE_NONE";
        case AlongRayReduction::Integral: return "REDUCE_INTEGRAL";
        case AlongRayReduction::Maximum: return "REDUCE_MAXIMUM";
        case AlongRayReduction::Minimum: return "REDUCE_MINIMUM";
        case AlongRayReduction::Mean: return "REDUCE_MEAN";
    }
    return "REDUCE_NONE";
}

std::string_view rgbaOperatorMacro(RgbaOperator op) noexcept {
    switch (op) {
        case RgbaOperator::Merge: return "RGBA_MERGE";
        case RgbaOperator::Over: return "RGBA_OVER";
        case RgbaOperator::In: return "RGBA_IN";
        case RgbaOperator::Out: return "RGBA_OUT";
        case RgbaOperator::Atop: return "RGBA_ATOP";
        case RgbaOperator::Xor: return "RGBA_XOR";
    }
    return "RGBA_MERGE";
}

namespace {

/// Every integer the shaders see by name, with that name: the one place where a C++ constant meets
/// its GLSL spelling.
constexpr std::pair<std::string_view, int> kIntegerConstants[] = {
    {"LOC_RAYCAST_EYE", kRaycastEye},
    {"LOC_RAYCAST_RIGHT", kRaycastRight},
    {"LOC_RAYCAST_UP", kRaycastUp},
    {"LOC_RAYCAST_FORWARD", kRaycastForward},
    {"LOC_RAYCAST_VIEWPORT", kRaycastViewport},
    {"LOC_RAYCAST_PROJECTION", kRaycastProjection},
    {"LOC_RAYCAST_STEP", kRaycastStep},
    {"LOC_RAYCAST_DETAIL_LEVEL", kRaycastDetailLevel},
    {"LOC_RAYCAST_TOWARDS_LIGHT", kRaycastTowardsLight},
    {"LOC_RAYCAST_LIGHT_TERMS", kRaycastLightTerms},
    {"LOC_RAYCAST_VIEW_PROJECTION", kRaycastViewProjection},
    {"LOC_RAYCAST_TRANSLUCENT_LAYERS", kRaycastTranslucentLayers},
    {"LOC_MESH_VIEW_PROJECTION", kMeshViewProjection},
    {"LOC_MESH_EYE", kMeshEye},
    {"LOC_MESH_TOWARDS_LIGHT", kMeshTowardsLight},
    {"LOC_MESH_LIGHT_TERMS", kMeshLightTerms},
    {"LOC_MESH_MATERIAL_TERMS", kMeshMaterialTerms},
    {"LOC_MESH_OVERRIDE_COLOUR", kMeshOverrideColour},
    {"LOC_MESH_PEEL_LAYER", kMeshPeelLayer},
    {"LOC_MESH_OPACITY_CAP", kMeshOpacityCap},
    {"ATTRIB_POSITION", kAttribPosition},
    {"ATTRIB_NORMAL", kAttribNormal},
    {"ATTRIB_COLOUR", kAttribColour},
    {"ATTRIB_PART", kAttribPart},
    {"OUT_COLOUR", kOutColour},
    {"OUT_DISTANCE", kOutDistance},
    {"OUT_PART", kOutPart},
    {"UNIT_MESH_COLOUR", kUnitMeshColour},
    {"UNIT_MESH_DISTANCE", kUnitMeshDistance},
    {"UNIT_TRANSFER_TABLES", kUnitTransferTables},
    {"UNIT_VOLUMES", kUnitVolumes},
    {"UNIT_GRADIENTS", kUnitGradients},
    {"UNIT_BLOCK_RANGES", kUnitBlockRanges},
    {"UNIT_OPAQUE_FROM", kUnitOpaqueFrom},
    {"UNIT_TRANSLUCENT_COLOURS", kUnitTranslucentColours},
    {"UNIT_TRANSLUCENT_DISTANCES", kUnitTranslucentDistances},
    {"UNIT_PEEL_OPAQUE_DISTANCE", kUnitPeelOpaqueDistance},
    {"UNIT_PEEL_DISTANCES", kUnitPeelDistances},
    {"BINDING_LAYERS", kBindingLayers},
    {"BINDING_CLIP", kBindingClip},
    {"BINDING_CONDITIONS", kBindingConditions},
    {"BINDING_BRICK_FEEDBACK", kBindingBrickFeedback},
    {"LAYER_DRAWN", kLayerDrawn},
    {"LAYER_LIGHTING", kLayerLighting},
    {"LAYER_SUBSET", kLayerSubset},
    {"SKIP_COARSE_LEVEL", kSkipCoarseLevel},
    {"BRICK_SIZE", kBrickCells},
    {"BRICK_BORDER", kBrickBorderCells},
    {"STORED_BRICK_SIZE", kStoredBrickCells},
    {"MAX_LAYERS", kMaxLayers},
    {"TRANSFER_TABLE_SIZE", kTransferTableSize},
    {"MAX_SAMPLES", kMaxSamplesPerRay},
    {"MAX_CLIP_PLANES", kMaxClipPlanes},
    {"MAX_CONDITIONS", kMaxConditions},
    {"MAX_TRANSLUCENT_LAYERS", kMaxTranslucentLayers},
    {"COMPOSITING_MERGE", static_cast<int>(Compositing::Merge)},
    {"COMPOSITING_INTERLEAVED", static_cast<int>(Compositing::Interleaved)},
};

constexpr AlongRayReduction kReductions[] = {AlongRayReduction::None, AlongRayReduction::Integral, AlongRayReduction::Maximum,
                                             AlongRayReduction::Minimum, AlongRayReduction::Mean};

}  // namespace

std::string shaderDefines() {
    std::string d;
    for (const auto& [name, value] : kIntegerConstants) d += "#define " + std::string(name) + " " + std::to_string(value) + "\n";
    // Floats keep the spelling the shaders always had (SKIP_BLOCK is used in float arithmetic).
    d += "#define SKIP_BLOCK " + std::to_string(kSkipBlock) + ".0\n";
    d += "#define NO_HIT " + std::to_string(kNoHit) + "\n";
    d += "#define OPAQUE_OPACITY " + glslFloatLiteral(Mesh::kOpaqueOpacity) + "\n";
    d += "#define OPERAND_BOX_SLACK " + glslFloatLiteral(kOperandBoxSlack) + "\n";
    for (AlongRayReduction r : kReductions) d += "#define " + std::string(reductionMacro(r)) + " " + std::to_string(static_cast<int>(r)) + "\n";
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) {
        d += "#define " + std::string(rgbaOperatorMacro(t.op)) + " " + std::to_string(static_cast<int>(t.op)) + "\n";
    }
    return d;
}

}  // namespace bauvox::render::shader

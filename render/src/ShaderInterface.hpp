#pragma once

#include <string>
#include <string_view>

#include "bauvox/core/RenderMode.hpp"
#include "bauvox/render/FrameSetup.hpp"

/// The numbers the C++ side and the GLSL side must agree on: uniform locations, texture units,
/// uniform-buffer bindings, flag bits and limits. Each is declared here once, as a C++ constant,
/// and handed to every shader as a #define of the same name (shaderDefines()), so the shaders
/// write `layout(location = LOC_RAYCAST_EYE)` and the C++ `glUniform3fv(shader::kRaycastEye, ...)`.
namespace bauvox::render::shader {

// Uniform locations of the ray-casting program (shaders/raycast/frame.glsl).
inline constexpr int kRaycastEye = 0;
inline constexpr int kRaycastRight = 1;
inline constexpr int kRaycastUp = 2;
inline constexpr int kRaycastForward = 3;
inline constexpr int kRaycastViewport = 4;
inline constexpr int kRaycastProjection = 5;
inline constexpr int kRaycastStep = 6;
inline constexpr int kRaycastDetailLevel = 7;  ///< float: the mip level dense volumes are sampled at
inline constexpr int kRaycastTowardsLight = 8;
inline constexpr int kRaycastLightTerms = 9;
inline constexpr int kRaycastViewProjection = 11;
inline constexpr int kRaycastTranslucentLayers = 12;

// Uniform locations of the mesh program (shaders/mesh.vert, shaders/mesh.frag).
inline constexpr int kMeshViewProjection = 0;
inline constexpr int kMeshEye = 1;
inline constexpr int kMeshTowardsLight = 2;
inline constexpr int kMeshLightTerms = 3;
inline constexpr int kMeshMaterialTerms = 4;
inline constexpr int kMeshOverrideColour = 5;
inline constexpr int kMeshPeelLayer = 6;    ///< int: -1 for the opaque pass, k for translucent layer k
inline constexpr int kMeshOpacityCap = 7;   ///< float: 1, or Mesh::kXrayOpacity for x-rayed parts

// Vertex attributes of the mesh program (shaders/mesh.vert).
inline constexpr int kAttribPosition = 0;
inline constexpr int kAttribNormal = 1;
inline constexpr int kAttribColour = 2;
/// uint: the part's index in Mesh::parts, one per instance (each part is drawn as instance 0 with
/// its index as base instance), for the part-id target.
inline constexpr int kAttribPart = 3;

// Fragment outputs of both programs: the colour and the ray distance targets (draw buffers 0 and 1).
inline constexpr int kOutColour = 0;
inline constexpr int kOutDistance = 1;
/// The mesh program's part-id target (draw buffer 2, R32UI): part index + 1, 0 where no part.
inline constexpr int kOutPart = 2;

// Texture units of the ray-casting program (shaders/raycast.frag, shaders/raycast/layers.glsl).
inline constexpr int kUnitMeshColour = 0;
inline constexpr int kUnitMeshDistance = 1;
inline constexpr int kUnitTransferTables = 2;
/// Layer i's volume is on unit kUnitVolumes + i, its gradient on kUnitGradients + i, its block
/// value ranges on kUnitBlockRanges + i.
inline constexpr int kUnitVolumes = 3;
inline constexpr int kUnitGradients = kUnitVolumes + kMaxLayers;
inline constexpr int kUnitBlockRanges = kUnitGradients + kMaxLayers;
inline constexpr int kUnitOpaqueFrom = kUnitBlockRanges + kMaxLayers;
/// The translucent layers the mesh pass peeled (2D array textures, kMaxTranslucentLayers layers):
/// shaded colour and opacity, and eye distance (kNoHit where a layer has no surface).
inline constexpr int kUnitTranslucentColours = kUnitOpaqueFrom + 1;
inline constexpr int kUnitTranslucentDistances = kUnitTranslucentColours + 1;
/// Texture units the ray caster needs in all.
inline constexpr int kTextureUnitCount = kUnitTranslucentDistances + 1;

// Texture units of the mesh program's peeling passes (shaders/mesh.frag).
inline constexpr int kUnitPeelOpaqueDistance = 0;  ///< the opaque pass's eye distance
inline constexpr int kUnitPeelDistances = 1;       ///< the layers peeled so far (2D array)

// Uniform-buffer bindings.
inline constexpr int kBindingLayers = 0;      ///< LayerBlock (raycast/layers.glsl), GlLayer[kMaxLayers]
inline constexpr int kBindingClip = 1;        ///< ClipBlock (raycast/masks.glsl), GlClip
inline constexpr int kBindingConditions = 2;  ///< ConditionBlock (raycast/masks.glsl), GlCondition[kMaxConditions]
/// Shader-storage binding of the streamed layers' brick feedback (BrickFeedback, raycast/layers.glsl):
/// per brick two uints, "a stand-in was sampled" and "the resident brick was sampled".
inline constexpr int kBindingBrickFeedback = 0;

// Bits of Layer.info.y.
inline constexpr int kLayerDrawn = 1;
inline constexpr int kLayerLighting = 2;
inline constexpr int kLayerSubset = 4;

/// Side of the blocks, in grid cells, whose value ranges let the maximum and minimum modes skip
/// samples that cannot change the result (SKIP_BLOCK in the shaders).
inline constexpr int kSkipBlock = 8;
/// The coarse skipping level of a dense layer's block ranges (SKIP_COARSE_LEVEL in the shaders): mip
/// level kSkipCoarseLevel of the block-range texture, each texel the range of 2^kSkipCoarseLevel
/// blocks per axis (4^3 blocks, 32^3 cells); the last texel along an axis also covers the blocks
/// that GL's rounded-down level size leaves over (uploadBlocks in VolumeTextureCache.cpp).
inline constexpr int kSkipCoarseLevel = 2;

/// A bricked layer's bricks (core's BrickedVolume: kBrickSize cells plus kBrickBorder on each side,
/// kStoredBrickSize stored): BRICK_SIZE, BRICK_BORDER and STORED_BRICK_SIZE in the shaders.
inline constexpr int kBrickCells = 32;
inline constexpr int kBrickBorderCells = 1;
inline constexpr int kStoredBrickCells = kBrickCells + 2 * kBrickBorderCells;
/// Texels per brick in a bricked layer's page table (VolumeTextureCache.cpp, uploadBricked): one
/// (slot or uniform value, range) for one unlit step; three for two steps or lighting (the second
/// step's entry and the gradient's slot, the uniform gradient).
inline constexpr int kPageTexelsOneStep = 1;
inline constexpr int kPageTexelsFull = 3;

/// The GLSL constant of an along-ray reduction ("REDUCE_MAXIMUM"); the argument integrateAlongRay
/// (shaders/modes/along_ray.glsl) switches on.
std::string_view reductionMacro(AlongRayReduction reduction) noexcept;

/// The GLSL constant of an RGBA operator between layers ("RGBA_ATOP"); the literal argument of
/// compose (shaders/raycast/operators.glsl) in the generated code.
std::string_view rgbaOperatorMacro(RgbaOperator op) noexcept;

/// The #define lines every shader gets after its #version: every constant above under its GLSL
/// name (LOC_*, UNIT_*, BINDING_*, LAYER_*), the reductions (REDUCE_*), the RGBA operators (RGBA_*) and the limits
/// (MAX_LAYERS, TRANSFER_TABLE_SIZE, ...).
std::string shaderDefines();

}  // namespace bauvox::render::shader

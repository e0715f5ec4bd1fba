#version 450 core
// Pass 2: one ray per pixel through every volume layer, ended at the building mesh.
//
// 1. Bounded modes (boundary, cross-section, the opaque surface of transparent-opaque boundary)
//    find their nearest hit; the nearest of those and the mesh is t_end, and its colour is what
//    lies behind everything else. Hits of different layers occlude each other by depth.
// 2. Unbounded contributions are integrated up to t_end, each on its own (accumulation, maximum,
//    minimum, average, transparent boundary, the transparent surface of transparent-opaque
//    boundary, cloud; cloud layers together when compositing is interleaved) and combined by
//    each layer's RGBA operator with the layers below it (raycast/operators.glsl; by default
//    VoluViz's order-free merge), then laid over what lies behind:
//      A = 1 - prod(1 - a_i),  C = sum(c_i a_i) / sum(a_i),  out = C A + behind (1 - A).
// 3. Translucent surfaces (glazing, x-rayed parts; peeled by the mesh pass) in front of t_end cut
//    the ray into segments. The depth-ordered contributions (transparent surfaces, clouds) are
//    merged per segment, and segments and surfaces composited front to back:
//      out = sum_s T_s A_s C_s + sum_k T'_k a_k c_k + T behind.
//    The along-ray projections have no depth: they span [0, t_end] and merge into the first segment.
// ReferenceRenderer::tracePixel is the CPU mirror.

#define RAYCAST_LAYERS 1
#include "raycast/frame.glsl"
#include "raycast/layers.glsl"
#include "raycast/masks.glsl"
#include "raycast/operators.glsl"
#include "raycast/shading.glsl"
#include "modes/contours.glsl"
#include "modes/along_ray.glsl"
#include "modes/boundary.glsl"
#include "modes/cross_section.glsl"
#include "modes/cloud.glsl"

layout(binding = UNIT_MESH_COLOUR) uniform sampler2D u_meshColour;
layout(binding = UNIT_MESH_DISTANCE) uniform sampler2D u_meshDistance;
layout(binding = UNIT_TRANSLUCENT_COLOURS) uniform sampler2DArray u_translucentColours;
layout(binding = UNIT_TRANSLUCENT_DISTANCES) uniform sampler2DArray u_translucentDistances;
layout(location = LOC_RAYCAST_TRANSLUCENT_LAYERS) uniform int u_translucentLayers;

layout(location = OUT_COLOUR) out vec4 o_colour;
layout(location = OUT_DISTANCE) out float o_distance;

// The per-layer steps the generated code calls. Every `i`, `reduction`, `opaque`, `masked`, `lighting` and `skipEmpty`
// argument there is a literal, so each layer is compiled for its own mode with constant sampler indices.

void boundedBoundary(int i, vec3 direction, inout float tEnd, inout vec3 behind, bool opaque, bool masked, bool skipEmpty) {
    Segment s;
    if (!layerSegment(i, u_eye, direction, tEnd, s)) return;
    float threshold = opaque ? u_layers[i].thresholds.y : u_layers[i].thresholds.x;
    float tHit;
    if (firstRisingCrossing(i, s, direction, threshold, masked, skipEmpty, tHit) && tHit < tEnd) {
        vec4 colour = opaque ? u_layers[i].opaqueColour : u_layers[i].surfaceColour;
        vec4 terms = opaque ? u_layers[i].opaqueTerms : u_layers[i].surfaceTerms;
        tEnd = tHit;
        vec3 n = layerNormal(i, s.origin + tHit * s.direction, direction);
        behind = contourOver(i, shadeSurface(colour.rgb, terms, n, direction), u_eye + tHit * direction, tHit, direction, n);
    }
}

void boundedCrossSection(int i, vec3 direction, inout float tEnd, inout vec3 behind, bool masked) {
    Segment s;
    if (!layerSegment(i, u_eye, direction, tEnd, s)) return;
    float tHit;
    vec3 colour;
    if (crossSectionHit(i, s, direction, masked, tHit, colour) && tHit < tEnd) {
        tEnd = tHit;
        behind = colour;
    }
}

vec4 alongRayLayer(int i, vec3 direction, float tEnd, int reduction, bool masked, bool skipEmpty) {
    Segment s;
    return layerSegment(i, u_eye, direction, tEnd, s) ? integrateAlongRay(i, s, direction, reduction, masked, skipEmpty) : vec4(0.0);
}

/// Layer i's segment from tStart (a translucent surface, or 0) on.
bool layerSegmentFrom(int i, vec3 direction, float tStart, float tEnd, out Segment s) {
    if (!layerSegment(i, u_eye, direction, tEnd, s)) return false;
    s.t0 = max(s.t0, tStart);
    return s.t1 > s.t0;
}

vec4 transparentLayer(int i, vec3 direction, float tStart, float tEnd, bool masked, bool skipEmpty) {
    Segment s;
    if (!layerSegmentFrom(i, direction, tStart, tEnd, s)) return vec4(0.0);
    return transparentSurfaces(i, s, direction, u_layers[i].thresholds.x, u_layers[i].surfaceColour,
                               u_layers[i].surfaceTerms, masked, skipEmpty);
}

vec4 cloudLayer(int i, vec3 direction, float tStart, float tEnd, bool masked, bool lighting, bool skipEmpty) {
    Segment s;
    return layerSegmentFrom(i, direction, tStart, tEnd, s) ? integrateCloud(i, s, direction, masked, lighting, skipEmpty) : vec4(0.0);
}

// Generated per frame configuration (RaycastProgram.cpp):
//   void boundedLayers(vec3 direction, inout float tEnd, inout vec3 behind);  step 1
//   void segmentLayers(vec3 direction, float tStart, float tStop, float tEnd, bool wholeRay, inout Merge m);
//     step 2: the contributions of [tStart, tStop] (and, when wholeRay, the along-ray projections
//     over [0, tEnd]), each composed with the layers below it by its operator (raycast/operators.glsl)
#pragma bauvox insert layers

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec3 behind = texelFetch(u_meshColour, pixel, 0).rgb;
    float tEnd = texelFetch(u_meshDistance, pixel, 0).r;
    vec3 direction = pixelRayDirection(gl_FragCoord.xy);

    boundedLayers(direction, tEnd, behind);
    // Front to back: segment k ends at translucent layer k (the layers are sorted by distance).
    vec3 colour = vec3(0.0);
    float transmittance = 1.0;
    float tStart = 0.0;
    for (int k = 0; k <= u_translucentLayers; ++k) {
        float tSurface = k < u_translucentLayers ? texelFetch(u_translucentDistances, ivec3(pixel, k), 0).r : NO_HIT;
        bool surface = tSurface < tEnd;
        Merge m = Merge(vec3(0.0), 0.0, 1.0);
        segmentLayers(direction, tStart, surface ? tSurface : tEnd, tEnd, k == 0, m);
        if (m.alphaSum > 0.0) colour += transmittance * (1.0 - m.transmittance) * (m.weighted / m.alphaSum);
        transmittance *= m.transmittance;
        if (!surface) break;
        vec4 pane = texelFetch(u_translucentColours, ivec3(pixel, k), 0);
        colour += transmittance * pane.a * pane.rgb;
        transmittance *= 1.0 - pane.a;
        tStart = tSurface;
    }
    o_colour = vec4(colour + transmittance * behind, 1.0);

    // The nearest opaque surface (mesh or bounded hit): its distance, and its depth for the depth test.
    o_distance = tEnd;
    if (tEnd >= NO_HIT) {
        gl_FragDepth = 1.0;
    } else {
        vec4 clip = u_viewProjection * vec4(u_eye + tEnd * direction, 1.0);
        gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);
    }
}

#version 450 core
// Pass 2: one ray per pixel through every volume layer, ended at the building mesh.
//
// 1. Bounded modes (boundary, cross-section, the opaque surface of transparent-opaque boundary)
//    find their nearest hit; the nearest of those and the mesh is t_end, and its colour is what
//    lies behind everything else. Hits of different layers occlude each other by depth.
// 2. Unbounded contributions are integrated up to t_end, each on its own (accumulation, maximum,
//    minimum, average, transparent boundary, the transparent surface of transparent-opaque
//    boundary, cloud; cloud layers together when compositing is interleaved) and combined with
//    VoluViz's merge operator over what lies behind:
//      A = 1 - prod(1 - a_i),  C = sum(c_i a_i) / sum(a_i),  out = C A + behind (1 - A).
// ReferenceRenderer::tracePixel is the CPU mirror.

#define RAYCAST_LAYERS 1
#include "raycast/frame.glsl"
#include "raycast/layers.glsl"
#include "raycast/masks.glsl"
#include "raycast/shading.glsl"
#include "modes/along_ray.glsl"
#include "modes/boundary.glsl"
#include "modes/cross_section.glsl"
#include "modes/cloud.glsl"

layout(binding = 0) uniform sampler2D u_meshColour;
layout(binding = 1) uniform sampler2D u_meshDistance;

layout(location = 0) out vec4 o_colour;
layout(location = 1) out float o_distance;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec3 behind = texelFetch(u_meshColour, pixel, 0).rgb;
    float tEnd = texelFetch(u_meshDistance, pixel, 0).r;
    vec3 direction = pixelRayDirection(gl_FragCoord.xy);

    // 1. Bounded hits.
    for (int i = 0; i < u_layerCount; ++i) {
        if (!layerHas(i, LAYER_DRAWN)) continue;
        int mode = u_layers[i].info.x;
        if (mode != MODE_BOUNDARY && mode != MODE_CROSS_SECTION && mode != MODE_TRANSPARENT_OPAQUE_BOUNDARY) continue;
        Segment s;
        if (!layerSegment(i, u_eye, direction, tEnd, s)) continue;
        float tHit;
        if (mode == MODE_CROSS_SECTION) {
            vec3 colour;
            if (crossSectionHit(i, s, direction, tHit, colour) && tHit < tEnd) {
                tEnd = tHit;
                behind = colour;
            }
            continue;
        }
        bool opaque = mode == MODE_TRANSPARENT_OPAQUE_BOUNDARY;
        float threshold = opaque ? u_layers[i].thresholds.y : u_layers[i].thresholds.x;
        if (firstRisingCrossing(i, s, direction, threshold, tHit) && tHit < tEnd) {
            vec4 colour = opaque ? u_layers[i].opaqueColour : u_layers[i].surfaceColour;
            vec4 terms = opaque ? u_layers[i].opaqueTerms : u_layers[i].surfaceTerms;
            tEnd = tHit;
            behind = shadeSurface(colour.rgb, terms, layerNormal(i, s.origin + tHit * s.direction, direction), direction);
        }
    }

    // 2. Unbounded contributions up to tEnd, merged.
    vec3 weighted = vec3(0.0);
    float alphaSum = 0.0;
    float transmittance = 1.0;
    bool interleaved = u_compositing == COMPOSITING_INTERLEAVED;
    for (int i = 0; i < u_layerCount; ++i) {
        if (!layerHas(i, LAYER_DRAWN)) continue;
        int mode = u_layers[i].info.x;
        if (mode == MODE_BOUNDARY || mode == MODE_CROSS_SECTION || (mode == MODE_CLOUD && interleaved)) continue;
        Segment s;
        if (!layerSegment(i, u_eye, direction, tEnd, s)) continue;
        vec4 c;
        if (mode == MODE_TRANSPARENT_BOUNDARY || mode == MODE_TRANSPARENT_OPAQUE_BOUNDARY) {
            c = transparentSurfaces(i, s, direction, u_layers[i].thresholds.x, u_layers[i].surfaceColour,
                                    u_layers[i].surfaceTerms);
        } else if (mode == MODE_CLOUD) {
            c = integrateCloud(i, s, direction);
        } else {
            c = integrateAlongRay(i, s, direction);
        }
        weighted += c.rgb * c.a;
        alphaSum += c.a;
        transmittance *= 1.0 - c.a;
    }
    if (interleaved) {
        vec4 c = integrateInterleavedClouds(direction, tEnd);
        weighted += c.rgb * c.a;
        alphaSum += c.a;
        transmittance *= 1.0 - c.a;
    }
    float alpha = 1.0 - transmittance;
    vec3 colour = alphaSum > 0.0 ? weighted / alphaSum : vec3(0.0);
    o_colour = vec4(colour * alpha + behind * (1.0 - alpha), 1.0);

    // The nearest opaque surface (mesh or bounded hit): its distance, and its depth for the depth test.
    o_distance = tEnd;
    if (tEnd >= NO_HIT) {
        gl_FragDepth = 1.0;
    } else {
        vec4 clip = u_viewProjection * vec4(u_eye + tEnd * direction, 1.0);
        gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);
    }
}

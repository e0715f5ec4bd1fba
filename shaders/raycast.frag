#version 450 core
// Pass 2: one ray per pixel through every volume layer, ended at the building mesh.
//
// Bounded modes (boundary, cross-section, transparent-opaque boundary) will lower tEnd to their
// nearest hit before the loop below; the unbounded modes are integrated up to tEnd, each layer
// on its own, and combined with VoluViz's merge operator over the colour at tEnd:
//   A = 1 - prod(1 - a_i),  C = sum(c_i a_i) / sum(a_i),  out = C A + behind (1 - A).
// ReferenceRenderer::shadePixel is the CPU mirror.

#include "raycast/frame.glsl"
#include "raycast/layers.glsl"
#include "modes/along_ray.glsl"

layout(binding = 0) uniform sampler2D u_meshColour;
layout(binding = 1) uniform sampler2D u_meshDistance;

layout(location = 0) out vec4 o_colour;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec3 behind = texelFetch(u_meshColour, pixel, 0).rgb;
    float tEnd = texelFetch(u_meshDistance, pixel, 0).r;
    vec3 direction = pixelRayDirection(gl_FragCoord.xy);

    vec3 weighted = vec3(0.0);
    float alphaSum = 0.0;
    float transmittance = 1.0;
    for (int i = 0; i < u_layerCount; ++i) {
        Segment s;
        if (!layerSegment(i, u_eye, direction, tEnd, s)) continue;
        vec4 c = integrateAlongRay(i, s);
        weighted += c.rgb * c.a;
        alphaSum += c.a;
        transmittance *= 1.0 - c.a;
    }
    float alpha = 1.0 - transmittance;
    vec3 colour = alphaSum > 0.0 ? weighted / alphaSum : vec3(0.0);
    o_colour = vec4(colour * alpha + behind * (1.0 - alpha), 1.0);
}

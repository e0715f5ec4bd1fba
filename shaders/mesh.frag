#version 450 core
// Pass 1: the building mesh, Blinn-Phong with the model's material (plain Lambert by default),
// and the distance from the eye along the pixel's ray, which ends the rays of pass 2.
// ReferenceRenderer::traceMesh computes the same.

#include "raycast/masks.glsl"

in vec3 v_position;
in vec3 v_normal;
in vec4 v_colour;

layout(location = LOC_MESH_EYE) uniform vec3 u_eye;
layout(location = LOC_MESH_TOWARDS_LIGHT) uniform vec3 u_towardsLight;
layout(location = LOC_MESH_LIGHT_TERMS) uniform vec3 u_lightTerms;      // light ambient, light diffuse, headlight (0 or 1)
layout(location = LOC_MESH_MATERIAL_TERMS) uniform vec4 u_materialTerms;   // ambient, diffuse, specular, shininess
layout(location = LOC_MESH_OVERRIDE_COLOUR) uniform vec4 u_overrideColour;  // rgb, a: 1 to use it instead of the vertex colour

layout(location = OUT_COLOUR) out vec4 o_colour;
layout(location = OUT_DISTANCE) out float o_distance;

void main() {
    // Glazing and other see-through surfaces are neither drawn nor end rays; nor are clipped parts.
    if (v_colour.a < SEE_THROUGH_OPACITY || modelClipped(v_position)) discard;
    vec3 toPoint = v_position - u_eye;
    vec3 d = normalize(toPoint);
    vec3 n = normalize(v_normal);
    if (dot(n, d) > 0.0) n = -n;
    vec3 l = u_lightTerms.z > 0.5 ? -d : u_towardsLight;
    vec3 albedo = u_overrideColour.a > 0.5 ? u_overrideColour.rgb : v_colour.rgb;
    float diffuse = max(dot(n, l), 0.0);
    float specular = u_materialTerms.z > 0.0 ? pow(max(dot(n, normalize(l - d)), 0.0), u_materialTerms.w) : 0.0;
    vec3 c = albedo * (u_lightTerms.x * u_materialTerms.x + u_lightTerms.y * u_materialTerms.y * diffuse) +
             vec3(u_lightTerms.y * u_materialTerms.z * specular);
    o_colour = vec4(clamp(c, 0.0, 1.0), 1.0);
    o_distance = length(toPoint);
}

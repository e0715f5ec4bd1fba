#version 450 core
// Pass 1: the building mesh, Blinn-Phong with the model's material (plain Lambert by default),
// and the distance from the eye along the pixel's ray, which ends the rays of pass 2.
// Run once for the opaque surfaces (u_peelLayer < 0), then once per translucent layer k
// (depth peeling): the nearest translucent surface in front of the opaque one and behind layer
// k - 1. ReferenceRenderer::traceMesh and translucentHits compute the same. Both write the
// part's index + 1 to the part-id target (the opaque pass's and peeled layer 0's: picking).

#include "raycast/masks.glsl"

in vec3 v_position;
in vec3 v_normal;
in vec4 v_colour;
flat in uint v_part;

layout(location = LOC_MESH_EYE) uniform vec3 u_eye;
layout(location = LOC_MESH_TOWARDS_LIGHT) uniform vec3 u_towardsLight;
layout(location = LOC_MESH_LIGHT_TERMS) uniform vec3 u_lightTerms;      // light ambient, light diffuse, headlight (0 or 1)
layout(location = LOC_MESH_MATERIAL_TERMS) uniform vec4 u_materialTerms;   // ambient, diffuse, specular, shininess
layout(location = LOC_MESH_OVERRIDE_COLOUR) uniform vec4 u_overrideColour;  // rgb, a: 1 to use it instead of the vertex colour
layout(location = LOC_MESH_PEEL_LAYER) uniform int u_peelLayer;
layout(location = LOC_MESH_OPACITY_CAP) uniform float u_opacityCap;

layout(binding = UNIT_PEEL_OPAQUE_DISTANCE) uniform sampler2D u_opaqueDistance;
layout(binding = UNIT_PEEL_DISTANCES) uniform sampler2DArray u_peeledDistances;

layout(location = OUT_COLOUR) out vec4 o_colour;
layout(location = OUT_DISTANCE) out float o_distance;
layout(location = OUT_PART) out uint o_part;

void main() {
    // Clipped parts are neither drawn nor end rays.
    if (modelClipped(v_position)) discard;
    vec3 toPoint = v_position - u_eye;
    float distance = length(toPoint);
    float opacity = min(v_colour.a, u_opacityCap);
    bool translucent = opacity < OPAQUE_OPACITY;  // Mesh::isTranslucent
    if (u_peelLayer < 0) {
        if (translucent) discard;
    } else {
        ivec2 pixel = ivec2(gl_FragCoord.xy);
        if (!translucent || distance >= texelFetch(u_opaqueDistance, pixel, 0).r) discard;
        // The same fragment computes the same distance in every pass, so <= peels it exactly.
        if (u_peelLayer > 0 && distance <= texelFetch(u_peeledDistances, ivec3(pixel, u_peelLayer - 1), 0).r) discard;
    }
    vec3 d = normalize(toPoint);
    vec3 n = normalize(v_normal);
    if (dot(n, d) > 0.0) n = -n;
    vec3 l = u_lightTerms.z > 0.5 ? -d : u_towardsLight;
    vec3 albedo = u_overrideColour.a > 0.5 ? u_overrideColour.rgb : v_colour.rgb;
    float diffuse = max(dot(n, l), 0.0);
    float specular = u_materialTerms.z > 0.0 ? pow(max(dot(n, normalize(l - d)), 0.0), u_materialTerms.w) : 0.0;
    vec3 c = albedo * (u_lightTerms.x * u_materialTerms.x + u_lightTerms.y * u_materialTerms.y * diffuse) +
             vec3(u_lightTerms.y * u_materialTerms.z * specular);
    o_colour = vec4(clamp(c, 0.0, 1.0), translucent ? opacity : 1.0);
    o_distance = distance;
    o_part = v_part + 1u;
}

#version 450 core
// Pass 1: two-sided Lambert plus ambient, and the distance from the eye along the pixel's ray,
// which ends the rays of pass 2. ReferenceRenderer::traceMesh computes the same.

in vec3 v_position;
in vec3 v_normal;
in vec4 v_colour;

layout(location = 1) uniform vec3 u_eye;
layout(location = 2) uniform vec3 u_towardsLight;
layout(location = 3) uniform vec3 u_lightTerms;  // ambient, diffuse, headlight (0 or 1)

layout(location = 0) out vec4 o_colour;
layout(location = 1) out float o_distance;

void main() {
    // Glazing and other see-through surfaces are neither drawn nor end rays.
    if (v_colour.a < SEE_THROUGH_OPACITY) discard;
    vec3 toPoint = v_position - u_eye;
    vec3 d = normalize(toPoint);
    vec3 n = normalize(v_normal);
    if (dot(n, d) > 0.0) n = -n;
    vec3 towardsLight = u_lightTerms.z > 0.5 ? -d : u_towardsLight;
    float lambert = max(dot(n, towardsLight), 0.0);
    o_colour = vec4(clamp(v_colour.rgb * (u_lightTerms.x + u_lightTerms.y * lambert), 0.0, 1.0), 1.0);
    o_distance = length(toPoint);
}

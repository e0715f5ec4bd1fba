// Per-frame uniforms of the ray caster and the primary ray (mirrors PixelRays::direction).

layout(location = 0) uniform vec3 u_eye;
layout(location = 1) uniform vec3 u_right;
layout(location = 2) uniform vec3 u_up;
layout(location = 3) uniform vec3 u_forward;
layout(location = 4) uniform vec2 u_viewport;     // width, height in pixels
layout(location = 5) uniform vec2 u_projection;   // tan(fovY / 2), aspect
layout(location = 6) uniform float u_step;        // building metres between samples
layout(location = 8) uniform vec3 u_towardsLight; // unit, building frame
layout(location = 9) uniform vec3 u_lightTerms;   // light ambient, light diffuse, headlight (0 or 1)
layout(location = 11) uniform mat4 u_viewProjection;

vec3 pixelRayDirection(vec2 fragCoord) {
    vec2 ndc = fragCoord / u_viewport * 2.0 - 1.0;
    return normalize(u_forward + (ndc.x * u_projection.x * u_projection.y) * u_right +
                     (ndc.y * u_projection.x) * u_up);
}

/// The direction towards the light for a ray going along `direction`.
vec3 towardsLight(vec3 direction) {
    return u_lightTerms.z > 0.5 ? -direction : u_towardsLight;
}

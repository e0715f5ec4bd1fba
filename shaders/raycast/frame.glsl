// Per-frame uniforms of the ray caster and the primary ray (mirrors PixelRays::direction).

layout(location = LOC_RAYCAST_EYE) uniform vec3 u_eye;
layout(location = LOC_RAYCAST_RIGHT) uniform vec3 u_right;
layout(location = LOC_RAYCAST_UP) uniform vec3 u_up;
layout(location = LOC_RAYCAST_FORWARD) uniform vec3 u_forward;
layout(location = LOC_RAYCAST_VIEWPORT) uniform vec2 u_viewport;     // width, height in pixels
layout(location = LOC_RAYCAST_PROJECTION) uniform vec2 u_projection;   // tan(fovY / 2), aspect
layout(location = LOC_RAYCAST_STEP) uniform float u_step;        // building metres between samples
layout(location = LOC_RAYCAST_DETAIL_LEVEL) uniform float u_detailLevel; // mip level of dense volumes (0: full detail)
layout(location = LOC_RAYCAST_TOWARDS_LIGHT) uniform vec3 u_towardsLight; // unit, building frame
layout(location = LOC_RAYCAST_LIGHT_TERMS) uniform vec3 u_lightTerms;   // light ambient, light diffuse, headlight (0 or 1)
layout(location = LOC_RAYCAST_VIEW_PROJECTION) uniform mat4 u_viewProjection;

vec3 pixelRayDirection(vec2 fragCoord) {
    vec2 ndc = fragCoord / u_viewport * 2.0 - 1.0;
    return normalize(u_forward + (ndc.x * u_projection.x * u_projection.y) * u_right +
                     (ndc.y * u_projection.x) * u_up);
}

/// The direction towards the light for a ray going along `direction`.
vec3 towardsLight(vec3 direction) {
    return u_lightTerms.z > 0.5 ? -direction : u_towardsLight;
}

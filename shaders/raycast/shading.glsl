// Blinn-Phong shading of a surface point (mirrors shadeSurface in ReferenceRenderer.cpp):
//   colour * (La * ka + Ld * kd * max(n.l, 0)) + Ld * ks * max(n.h, 0)^shininess
// with the normal turned towards the viewer (surfaces are two-sided).

vec3 shadeSurface(vec3 colour, vec4 terms, vec3 normal, vec3 direction) {
    vec3 n = normal;
    if (dot(n, direction) > 0.0) n = -n;
    vec3 l = towardsLight(direction);
    vec3 h = normalize(l - direction);
    float diffuse = max(dot(n, l), 0.0);
    float specular = terms.z > 0.0 ? pow(max(dot(n, h), 0.0), terms.w) : 0.0;
    return clamp(colour * (u_lightTerms.x * terms.x + u_lightTerms.y * terms.y * diffuse) +
                     vec3(u_lightTerms.y * terms.z * specular), 0.0, 1.0);
}

/// The outward unit normal of layer i's iso-surface at index position q (minus the gradient,
/// carried to the building frame); the view direction when the gradient vanishes.
vec3 layerNormal(int i, vec3 q, vec3 direction) {
    vec3 g = mat3(u_layers[i].normalMatrix) * sampleGradient(i, q);
    float len = length(g);
    return len > 1e-20 ? -g / len : -direction;
}

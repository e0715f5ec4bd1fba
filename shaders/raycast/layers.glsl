// The volume layers: their uniforms, their textures and the ray segment through each one.
// The C++ mirror is GlLayerBlock in render/src/GlRenderer.cpp (std140).

struct Layer {
    mat4 buildingToIndex;  // building position -> continuous grid index
    vec4 dims;             // xyz: grid dimensions
    vec4 valueMap;         // x: texel -> data value, y: TF domain min, z: 1 / (max - min), w: accumulation scale
    ivec4 info;            // x: render mode (MODE_*)
};

layout(std140, binding = 0) uniform LayerBlock {
    Layer u_layers[MAX_LAYERS];
};

layout(binding = 2) uniform sampler2D u_transferFunctions;  // one row per layer
layout(binding = 3) uniform sampler3D u_volumes[MAX_LAYERS];

/// The part of a ray that lies in one layer's box, in the layer's index space. t is the building
/// distance along the unit ray, so it is shared by all layers.
struct Segment {
    vec3 origin;     // eye in index space
    vec3 direction;  // ray direction in index space (not unit)
    float t0, t1;
};

vec3 safeDirection(vec3 d) {
    const float eps = 1e-12;
    return vec3(abs(d.x) < eps ? eps : d.x, abs(d.y) < eps ? eps : d.y, abs(d.z) < eps ? eps : d.z);
}

/// Mirrors intersectBox() and the clamp to [0, tEnd] in ReferenceRenderer::integrateLayer.
bool layerSegment(int i, vec3 eye, vec3 direction, float tEnd, out Segment s) {
    mat4 m = u_layers[i].buildingToIndex;
    s.origin = (m * vec4(eye, 1.0)).xyz;
    s.direction = mat3(m) * direction;
    vec3 inv = 1.0 / safeDirection(s.direction);
    vec3 a = (vec3(0.0) - s.origin) * inv;
    vec3 b = (u_layers[i].dims.xyz - 1.0 - s.origin) * inv;
    vec3 tmin = min(a, b);
    vec3 tmax = max(a, b);
    s.t0 = max(max(max(tmin.x, tmin.y), tmin.z), 0.0);
    s.t1 = min(min(min(tmax.x, tmax.y), tmax.z), tEnd);
    return s.t1 > s.t0;
}

/// The data value at continuous grid index q (samples at integer indices, trilinear).
float sampleLayer(int i, vec3 q) {
    vec3 dims = u_layers[i].dims.xyz;
    return texture(u_volumes[i], (q + 0.5) / dims).r * u_layers[i].valueMap.x;
}

/// The transfer function of layer i at data value v (mirrors lookupTransfer()).
vec4 transfer(int i, float v) {
    float x = clamp((v - u_layers[i].valueMap.y) * u_layers[i].valueMap.z, 0.0, 1.0);
    float u = (x * float(TRANSFER_TABLE_SIZE - 1) + 0.5) / float(TRANSFER_TABLE_SIZE);
    return texture(u_transferFunctions, vec2(u, (float(i) + 0.5) / float(MAX_LAYERS)));
}

/// Sample k of n along a segment of the given length: its distance and weight. Samples sit in the
/// middle of each step; the last one in the middle of the remainder, weighted by it.
void sampleLayout(float t0, float len, int k, int n, out float t, out float w) {
    w = (k == n - 1) ? len - float(n - 1) * u_step : u_step;
    t = t0 + float(k) * u_step + 0.5 * w;
}

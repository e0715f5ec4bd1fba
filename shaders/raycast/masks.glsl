// What hides a sample: clip planes and the clip box (for the model and for chosen layers), and the
// conditions between layers. Mirrors ClipSetup / sampleKept in render/src/ReferenceRenderer.cpp.

layout(std140, binding = BINDING_CLIP) uniform ClipBlock {
    vec4 u_clipPlanes[MAX_CLIP_PLANES];  // xyz: normal (into the removed side), w: d; removed where dot(n, p) + d > 0
    ivec4 u_clipPlaneInfo[MAX_CLIP_PLANES];  // x: cuts the model
    vec4 u_clipBoxMin;
    vec4 u_clipBoxMax;
    ivec4 u_clipBoxInfo;  // x: enabled, y: removes the inside, z: cuts the model
    ivec4 u_clipCounts;   // x: number of planes
};

/// True if clip plane c (or the box, c == MAX_CLIP_PLANES) removes building point p.
bool clipRemoves(int c, vec3 p) {
    if (c < MAX_CLIP_PLANES) return dot(u_clipPlanes[c].xyz, p) + u_clipPlanes[c].w > 0.0;
    bool inside = all(greaterThanEqual(p, u_clipBoxMin.xyz)) && all(lessThanEqual(p, u_clipBoxMax.xyz));
    return u_clipBoxInfo.y != 0 ? inside : !inside;
}

/// True if the model is clipped away at p.
bool modelClipped(vec3 p) {
    for (int c = 0; c < u_clipCounts.x; ++c) {
        if (u_clipPlaneInfo[c].x != 0 && clipRemoves(c, p)) return true;
    }
    return u_clipBoxInfo.x != 0 && u_clipBoxInfo.z != 0 && clipRemoves(MAX_CLIP_PLANES, p);
}

#ifdef RAYCAST_LAYERS
struct Condition {
    ivec4 info;   // x: source layer, y: passes outside the source's box / where it has no data
    vec4 range;   // x: min, y: max (the source layer's data units)
};

layout(std140, binding = BINDING_CONDITIONS) uniform ConditionBlock {
    Condition u_conditions[MAX_CONDITIONS];
};

/// True if layer i shows building point p: no clip that cuts the layer removes it, and every
/// condition of the layer holds there.
bool sampleKept(int i, vec3 p) {
    int mask = u_layers[i].info.z;
    if (mask != 0) {
        for (int c = 0; c <= MAX_CLIP_PLANES; ++c) {
            if ((mask & (1 << c)) != 0 && clipRemoves(c, p)) return false;
        }
    }
    int first = u_layers[i].conditionRange.x;
    for (int k = 0; k < u_layers[i].conditionRange.y; ++k) {
        Condition c = u_conditions[first + k];
        int j = c.info.x;
        vec3 q = (u_layers[j].buildingToIndex * vec4(p, 1.0)).xyz;
        bool outside = any(lessThan(q, vec3(0.0))) || any(greaterThan(q, u_layers[j].dims.xyz - 1.0));
        float v = outside ? 0.0 : sampleLayer(j, q);
        bool pass = (outside || isnan(v)) ? c.info.y != 0 : (v >= c.range.x && v <= c.range.y);
        if (!pass) return false;
    }
    return true;
}

/// The data value of layer i at distance t along segment s, in `v`; false when the sample is
/// hidden (masks) or has no data (NaN). `masked` is a literal at every call site.
bool keptValue(int i, Segment s, vec3 direction, float t, bool masked, out float v) {
    v = 0.0;
    if (masked && !sampleKept(i, u_eye + t * direction)) return false;
    v = sampleAt(i, s, t);
    return !isnan(v);
}
#endif
